"""Bundled training configs (YAML): ``paper`` (Table 2) and ``fast`` (tuned for a 2-core CPU)."""
