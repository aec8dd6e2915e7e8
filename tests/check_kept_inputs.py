"""ctest check: every .h5 input a README of kept inputs names is in the source tree and, in a
git checkout, tracked by git (a file that .gitignore drops exists only on the machine that
made it: fuzz/libhdf5-findings/ once named two such files).
    check_kept_inputs.py SOURCE_DIR
"""
import os
import re
import subprocess
import sys

READMES = ["fuzz/libhdf5-findings/README.md", "tests/data/h5md/README.md"]
NAME = re.compile(r"[A-Za-z0-9_./-]+\.h5\b")


def named_files(source, readme):
    """The .h5 files @p readme names, as paths relative to @p source (a bare name lives beside
    the README; wildcards such as damaged-*.h5 are descriptions, not names)."""
    with open(os.path.join(source, readme)) as f:
        text = f.read()
    names = []
    for match in NAME.finditer(text):
        name = match.group(0)
        if "*" in text[max(0, match.start() - 1):match.end()]:
            continue
        names.append(name if "/" in name else os.path.join(os.path.dirname(readme), name))
    return sorted(set(names))


def main():
    source = sys.argv[1]
    in_git = subprocess.run(["git", "-C", source, "rev-parse", "--is-inside-work-tree"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode == 0
    problems, checked = [], 0
    for readme in READMES:
        for name in named_files(source, readme):
            checked += 1
            if not os.path.isfile(os.path.join(source, name)):
                problems.append("%s names %s, which is not in the source tree" % (readme, name))
            elif in_git and subprocess.run(["git", "-C", source, "ls-files", "--error-unmatch", "--", name],
                                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode != 0:
                ignored = subprocess.run(["git", "-C", source, "check-ignore", "-q", name]).returncode == 0
                problems.append("%s names %s, which git does not track%s" %
                                (readme, name, " (.gitignore ignores it)" if ignored else ""))
    for problem in problems:
        print("check_kept_inputs: FAIL: " + problem)
    if problems:
        sys.exit(1)
    print("check_kept_inputs: OK (%d files named, all present%s)" % (checked, " and tracked by git" if in_git else ""))


main()
