#!/usr/bin/env python3
"""Runs a command REPEATS times under GNU time; prints {"wall_s": median, "peak_kb": max}.

    python3 benches/timed.py REPEATS STDOUT_FILE COMMAND...

Wall time from a monotonic clock here (GNU time's %e has 10 ms steps), peak resident
memory from GNU time's %M. The command's stdout of the last run goes to STDOUT_FILE.
"""

import json
import statistics
import subprocess
import sys
import tempfile
import time


def main():
    repeats, out, cmd = int(sys.argv[1]), sys.argv[2], sys.argv[3:]
    walls, peaks = [], []
    with tempfile.NamedTemporaryFile("r") as t:
        for _ in range(max(1, repeats)):
            with open(out, "wb") as stdout:
                start = time.perf_counter()
                subprocess.run(["/usr/bin/time", "-f", "%M", "-o", t.name, *cmd], stdout=stdout, check=True)
                walls.append(time.perf_counter() - start)
            t.seek(0)
            peaks.append(int(t.read().split()[-1]))
    print(json.dumps({"wall_s": statistics.median(walls), "peak_kb": max(peaks)}))


if __name__ == "__main__":
    main()
