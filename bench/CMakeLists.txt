# Benchmarks: programs that print figures (never timed unit tests).
