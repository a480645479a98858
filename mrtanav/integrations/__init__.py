"""Adapters to other libraries' APIs, one module per framework (each imports its framework; this
package imports none of them, so ``import mrtanav.integrations`` needs no extra):

* :mod:`mrtanav.integrations.gymnasium`: ``MRTAVectorEnv`` (a ``gymnasium.vector.VectorEnv``),
  ``MRTAJointEnv`` (one world, a ``gymnasium.Env``), ``check_vector_env``; importing it registers
  ``gymnasium.make("mrtanav/MRTA-v0")`` (core dependency);
* :mod:`mrtanav.integrations.sb3`: ``make_sb3_env``, ``SB3VecEnv``, ``ActiveRolloutBuffer``, ``SB3Policy``,
  ``load_sb3_zip`` (``pip install mrtanav[sb3]``);
* :mod:`mrtanav.integrations.pettingzoo`: ``MRTAParallelEnv`` (core dependency; ``mrtanav.make_parallel_env``);
* :mod:`mrtanav.integrations.torchrl`: ``MRTATorchRLEnv`` (``pip install mrtanav[torchrl]``);
* :mod:`mrtanav.integrations.benchmarl`: ``MRTABenchMARLTask``, ``export_policy``,
  ``load_benchmarl_policy`` (``--policy benchmarl:FILE``; ``pip install mrtanav[benchmarl]``).

Integrations sit above the core (they may import env, policies, train, eval, utils); nothing in
the core imports them.
"""
