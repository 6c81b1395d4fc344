"""The measured float32 error of the exported f far from the origin (benchmarks/export_accuracy.py)."""

#: Written into every export's header; the figures come from benchmarks/export_accuracy.py.
ERROR_NOTE = "(float32 error of f not yet measured)"
