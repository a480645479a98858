"""Evaluation: the paper's test protocol, metrics (TAI, collision categories) with CIs, figures, report."""
