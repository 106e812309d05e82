"""Extracts the paper's Tables S1-S8 from ../shared/paper/paper_tables.md (a transcription of
the paper's LaTeX tables) into two CSV files kept beside this script:

  paper_tables_clustering.csv  S1-S6: Ward clustering accuracy, precision, recall, F1
  paper_tables_svm.csv         S7-S8: SVM 5-fold CV accuracy at C = 0.5, 1, 2 (lenient scorer)

Usage: python3 reference/extract_paper_tables.py [PATH/TO/paper_tables.md]
"""
import csv
import io
import pathlib
import re
import sys

here = pathlib.Path(__file__).resolve().parent
source = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else here.parent.parent / "shared" / "paper" / "paper_tables.md"
text = source.read_text()
blocks = re.findall(r"### Table (S\d)[^\n]*\n+```csv\n(.*?)```", text, flags=re.S)
clustering, svm = [], []
for table, body in blocks:
    rows = list(csv.DictReader(io.StringIO(body)))
    (svm if "acc_C0.5" in rows[0] else clustering).extend(rows)
for name, rows in [("paper_tables_clustering.csv", clustering), ("paper_tables_svm.csv", svm)]:
    with open(here / name, "w", newline="") as out:
        writer = csv.DictWriter(out, fieldnames=list(rows[0].keys()), lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)
    print(f"{name}: {len(rows)} rows")
