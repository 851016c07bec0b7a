"""Make this interpreter import `sinew` from a build tree, through a .pth file.

Usage: python3 link_build_tree.py BUILD_PYTHON_DIR

Writes sinew-build-tree.pth, holding the single line BUILD_PYTHON_DIR, into the first
writable of:

1. this interpreter's site-packages for local installs, sysconfig's "purelib" (for Debian's
   /usr/bin/python3: /usr/local/lib/python3.X/dist-packages, which other interpreters, such
   as a pyenv one first on PATH, do not read);
2. its per-user site-packages (~/.local/lib/python3.X/site-packages), when user site
   directories are enabled.

Idempotent: a file that already says BUILD_PYTHON_DIR is left alone (and nothing is
printed); one that names another build tree is replaced, so the last tree built wins.
Removing the file undoes it. Never fails the build: when neither place is writable it
prints how to use PYTHONPATH instead.
"""

import os
import site
import sys
import sysconfig

PTH_NAME = "sinew-build-tree.pth"


def candidate_directories():
    """Site directories that would read our .pth file, most preferred first."""
    yield sysconfig.get_path("purelib")
    if site.ENABLE_USER_SITE:
        yield site.getusersitepackages()


def link(build_python_dir):
    """Write (or keep) the .pth file; return its path, or None if nowhere is writable."""
    line = os.path.abspath(build_python_dir) + "\n"
    for directory in candidate_directories():
        path = os.path.join(directory, PTH_NAME)
        try:
            with open(path, encoding="utf-8") as existing:
                if existing.read() == line:
                    return path
        except OSError:
            pass
        try:
            os.makedirs(directory, exist_ok=True)
            temporary = path + ".tmp"
            with open(temporary, "w", encoding="utf-8") as out:
                out.write(line)
            os.replace(temporary, path)
        except OSError:
            continue
        print(f"sinew: {sys.executable} now imports sinew from {line.strip()} (via {path})")
        return path
    return None


def main():
    """Entry point: link the build tree named on the command line."""
    if len(sys.argv) != 2:
        print(__doc__.splitlines()[2], file=sys.stderr)
        return 2
    if link(sys.argv[1]) is None:
        print(f"sinew: no writable site-packages for {sys.executable}; "
              f"use PYTHONPATH={os.path.abspath(sys.argv[1])} to import sinew from this build")
    return 0


if __name__ == "__main__":
    sys.exit(main())
