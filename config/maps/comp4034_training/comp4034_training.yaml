image: comp4034_training.pgm
resolution: 0.05
origin:
- -2.67601754506367
- -5.1540002754802625
- 0.0
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
