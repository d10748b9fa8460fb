"""The JSON file tools/bench-vs-cycles.sh and tools/quality-vs-cycles.sh write."""
import json
import math
import os


def write_results(path, r, measured):
    """Writes r to path whole (a temporary file, then a rename) after checking
    that every number in each of r's `measured` groups is finite and positive."""
    for k in measured:
        assert all(math.isfinite(v) and v > 0 for v in r[k].values()), r[k]
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(r, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)
