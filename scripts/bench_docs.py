"""What the bench scripts share: reading a run's solver statistics and putting a generated section
between the markers of a document (docs/performance.md)."""

import os
import subprocess
import sys


def solver_statistics(mesotherm, path):
    """The solver statistics of an H5MD output, from `mesotherm info`."""
    text = subprocess.run([mesotherm, "info", path, "--no-case"], capture_output=True, text=True, check=True).stdout
    stats, inside = {}, False
    for line in text.splitlines():
        if line.startswith("solver statistics"):
            inside = True
            continue
        if inside:
            if not line.startswith("  "):
                break
            name, value = line.split()
            stats[name] = float(value) if any(c in value for c in ".e") else int(value)
    return stats


def replace_between_markers(program, path, begin_marker, end_marker, body):
    """Puts @p body between the two markers of @p path (written whole, then renamed into place);
    exits naming @p program when the markers are missing."""
    text = open(path).read()
    begin, end = text.find(begin_marker), text.find(end_marker)
    if begin < 0 or end < begin:
        sys.exit(f"{program}: error: {path}: missing the markers\n  {begin_marker}\n  {end_marker}")
    tmp = path + ".tmp"
    open(tmp, "w").write(text[:begin + len(begin_marker)] + body + text[end:])
    os.replace(tmp, path)
