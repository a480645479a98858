"""Many training runs: sweeps over settings and seeds on Ray Tune, and statistics across seeds."""
