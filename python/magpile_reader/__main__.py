"""python3 -m magpile_reader FILE...: each file's kind, preset, parameter count and datasets with shape and units."""
import sys

from .reader import open_file


def main(paths):
    for path in paths:
        with open_file(path) as f:
            print(f"{path}: kind {f.kind}, preset {f.preset}, {len(f.parameters)} parameters")
            for p in f.datasets():
                a = f[p]
                print(f"  {p}  {a.dtype} {a.shape}  [{f.units(p)}]")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
