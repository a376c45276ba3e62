#!/usr/bin/env python3
# Compares two P6 images: prints the mean absolute difference per channel (0-255); refuses
# an image of another size or one more than 1.0 off on average.
import sys
def read(path):
    data = open(path, 'rb').read()
    parts = data.split(maxsplit=4)
    assert parts[0] == b'P6', path + ': not a P6 image'
    return int(parts[1]), int(parts[2]), parts[4]
w1, h1, a = read(sys.argv[1]); w2, h2, b = read(sys.argv[2])
if (w1, h1) != (w2, h2) or len(a) != len(b):
    print('size differs'); sys.exit(1)
d = sum(abs(x - y) for x, y in zip(a, b)) / len(a)
if d > 1.0:
    print('mean difference', d); sys.exit(1)
print(d)
