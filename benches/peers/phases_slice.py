"""What benches/peers/phases_render.py and benches/peers/phases_zoom.py share: their command line
(J_BO [DATA_DIR] [LABELS_CSV] ...) and the slice's rows of DATA_DIR/index.csv, as written by
benches/peers/phases_agreement.py."""
import csv
import os
import sys

CRATE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def arguments():
    """(j_bo as "0.00", data folder, {(j_bb, j_oo, j_bo): (paper, ours)}, remaining arguments)."""
    j_bo = f"{float(sys.argv[1]):.2f}"
    data = sys.argv[2] if len(sys.argv) > 2 else os.path.join(CRATE, "data")
    labels = {}
    if len(sys.argv) > 3:
        with open(sys.argv[3], newline="") as f:
            for r in csv.DictReader(f):
                labels[(r["j_bb"], r["j_oo"], r["j_bo"])] = (r["paper"], r["ours"])
    return j_bo, data, labels, sys.argv[4:]


def slice_rows(data, j_bo):
    """The index rows of the simulations on slice `j_bo`."""
    with open(os.path.join(data, "index.csv"), newline="") as f:
        return [r for r in csv.DictReader(f) if r["j_bo"] == j_bo]


def title_panel(ax, row, labels, fontsize):
    """Titles a sweep point's panel with its J values and the paper's/our phase."""
    paper, ours = labels.get((row["j_bb"], row["j_oo"], row["j_bo"]), ("", ""))
    ax.set_title(f"BB {row['j_bb']} OO {row['j_oo']}  {paper}/{ours}", fontsize=fontsize)


def save_sheet(fig, data, name, dpi):
    """Lays out, writes and prints the path of a slice's sheet of panels."""
    fig.tight_layout()
    out = os.path.join(data, name)
    fig.savefig(out, dpi=dpi)
    print(out)
