"""The measured float32 error of the exported f far from the origin (benchmarks/export_accuracy.py)."""

#: Written into every export's header; the figures come from benchmarks/export_accuracy.py
#: (mix16 and a design with tracks on every kind of field; WGSL on wgpu/lavapipe).
ERROR_NOTE = ("measured max |f - f_float64| over 2,048 segments near a design moved out with the eye: "
              "eye 10 from the origin 1e-6, 1,000: 2e-6, 100,000: 4e-5 to 3e-4.")
