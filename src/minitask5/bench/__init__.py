"""Benchmarks that print numbers with a baseline measured in the same run (``rosrun minitask5 benchmark``)."""
