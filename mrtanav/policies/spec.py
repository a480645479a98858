"""The one name grammar of ``--policy SPEC`` (and of every method list in compare, sweeps, tools).

::

    SPEC   := BASE ["+shield"]                 behind the action shield (docs/shield.md)
    BASE   := METHOD                           a registered method that can be evaluated by name
            | METHOD "-" MODE                  a method taking a goal-assignment mode (long-hungarian, fan-minmax)
            | MODE "-orca"                     the classical baselines (hungarian-orca, minmax-orca, ...)
            | FRAMEWORK ":" FILE               a file of another framework, loaded by its integration
            | FILE                             a policy or checkpoint file (.safetensors)
    FRAMEWORK := sb3                           a Stable-Baselines3 zip (the [sb3] extra)
            | benchmarl                        a BenchMARL checkpoint or exported actor (the [benchmarl] extra)
    MODE   := index | hungarian | minmax | greedy

:func:`parse_policy_spec` turns a string into a :class:`PolicySpec`; it reads which names are
methods from the one method registry (:mod:`mrtanav.policies.methods`), so a registered method
is named without editing this module.
"""

from __future__ import annotations

from dataclasses import dataclass

from mrtanav.env.assignment import MODES

SHIELD_SUFFIX = "+shield"
SB3_PREFIX = "sb3:"
# the FRAMEWORK prefixes (each one's loader: mrtanav.policies.registry.SPEC_LOADERS)
FRAMEWORKS = ("sb3", "benchmarl")
ORCA_SUFFIX = "-orca"


@dataclass(frozen=True)
class PolicySpec:
    """A parsed ``--policy`` string: exactly one of ``method`` / ``file`` is set.

    ``base`` is the spec without ``+shield`` (the name results are labelled with for a
    built-in); ``mode`` the goal-assignment mode of ``long-MODE``, ``fan-MODE`` and
    ``MODE-orca`` (None: the method's default); ``framework`` the prefix of ``FRAMEWORK:FILE``
    (one of :data:`FRAMEWORKS`; None: a file of mrtanav's own, or a method).
    """

    text: str
    base: str
    method: str | None = None
    mode: str | None = None
    file: str | None = None
    framework: str | None = None
    shield: bool = False

    @property
    def sb3(self) -> bool:
        """Whether ``file`` is a Stable-Baselines3 zip (``sb3:FILE``)."""
        return self.framework == "sb3"


def split_shield(spec: str) -> tuple[str, bool]:
    """``any-n+shield`` -> (``any-n``, True); any other spec -> (spec, False)."""
    if spec.endswith(SHIELD_SUFFIX) and len(spec) > len(SHIELD_SUFFIX):
        return spec[: -len(SHIELD_SUFFIX)], True
    return spec, False


def parse_policy_spec(spec: str, methods: dict[str, tuple[str, ...]]) -> PolicySpec:
    """Parse ``spec`` against ``methods``: each evaluable method name -> the modes it accepts
    as a ``-MODE`` suffix (``()``: none). Anything that is not a method form is a file."""
    if not isinstance(spec, str) or not spec:
        raise ValueError(f"--policy must be a non-empty string, got {spec!r}")
    base, shield = split_shield(spec)
    prefix, colon, rest = base.partition(":")
    if colon and prefix in FRAMEWORKS:
        return PolicySpec(spec, base, file=rest, framework=prefix, shield=shield)
    if base.endswith(ORCA_SUFFIX) and base[: -len(ORCA_SUFFIX)] in MODES and "orca" in methods:
        return PolicySpec(spec, base, method="orca", mode=base[: -len(ORCA_SUFFIX)], shield=shield)
    name, dash, mode = base.partition("-")
    if base in methods and base != "orca":
        return PolicySpec(spec, base, method=base, shield=shield)
    if dash and mode in methods.get(name, ()):
        return PolicySpec(spec, base, method=name, mode=mode, shield=shield)
    return PolicySpec(spec, base, file=base, shield=shield)
