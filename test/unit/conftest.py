"""Unit-tier settings: Hypothesis runs derandomized (the same examples on every run, as CI must)."""
from hypothesis import settings

settings.register_profile("minitask5", derandomize=True, deadline=None, max_examples=150, print_blob=True)
settings.load_profile("minitask5")
