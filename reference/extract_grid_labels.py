"""Writes reference/paper_grid_labels.csv: a phase for every point of the paper's 8 x 8 x 8
constant-population grid, from the 512-point ground-truth grid found in a third-party
reproduction of the paper (see reference/paper_grid_labels.md for where it is and why it is read
the way it is).

    python3 reference/extract_grid_labels.py SOURCE.py > reference/paper_grid_labels.csv

SOURCE.py: a text file holding the eight assignments `M1=[[...]]` ... `M8=[[...]]`, one line each
(as in 0506_update/pipeline.py of github hjxarchive/Multi-Chromatic-Spatial-Pattern-Classification
at commit e4bcccd4d579014516e899c1e68962b4389796f7). Only those lines are read, as literals.
"""
import ast
import re
import sys

VALUES = ["0.00", "0.01", "0.05", "0.09", "0.13", "0.17", "0.21", "0.25"]
# The source's codes skip 5 and 8; the twelve codes in increasing order are the paper's phases
# i-xii in order (the evidence is in paper_grid_labels.md).
CODES = [0, 1, 2, 3, 4, 6, 7, 9, 10, 11, 12, 13]
NUMERALS = ["i", "ii", "iii", "iv", "v", "vi", "vii", "viii", "ix", "x", "xi", "xii"]


def main(path):
    slices = {}
    for line in open(path, encoding="utf-8"):
        match = re.match(r"^M([1-8])\s*=\s*(\[.*\])\s*$", line)
        if match:
            slices[int(match.group(1))] = ast.literal_eval(match.group(2))
    if sorted(slices) != list(range(1, 9)):
        sys.exit(f"{path}: expected the assignments M1 ... M8, found {sorted(slices)}")
    phase_of = dict(zip(CODES, NUMERALS))
    print("population,j_bb,j_oo,j_bo,phase")
    # M<k> is the J_BO slice k; its rows are J_OO, its columns J_BB.
    for k in range(1, 9):
        grid = slices[k]
        assert len(grid) == 8 and all(len(row) == 8 for row in grid), f"M{k} is not 8 x 8"
        for b, j_bb in enumerate(VALUES):
            for o, j_oo in enumerate(VALUES):
                print(f"constant,{j_bb},{j_oo},{VALUES[k - 1]},{phase_of[grid[o][b]]}")


if __name__ == "__main__":
    main(sys.argv[1])
