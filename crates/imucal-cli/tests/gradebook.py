"""Reads calib's gradebook files as the course platforms document their CSV imports, and
prints what each would import as JSON: {"moodle": {id: grade}, "canvas": {id: score},
"points": points possible}.

Moodle ("Import grades from CSV", docs.moodle.org/en/Grade_import): a header row of column
names; the user is identified by one mapped column (here "ID number", mapped to the user
field "ID number") and each other mapped column is a grade item holding a number.

Canvas (Grades → Import, the gradebook export's layout): the columns Student, ID, SIS User
ID, SIS Login ID, Section, then one column per assignment; the row whose Student cell is
"Points Possible" (indented in the export) holds each assignment's points, not a student;
a student is matched by one of ID, SIS User ID, SIS Login ID.

Usage: python3 gradebook.py moodle.csv canvas.csv ITEM
"""

import csv
import json
import sys


def moodle(path, item):
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    out = {}
    for row in rows:
        ident = row["ID number"].strip()
        assert ident, row
        assert ident not in out, ident
        out[ident] = float(row[item])
    return out


def canvas(path, item):
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        header = next(reader)
        assert header[:5] == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"], header
        col = header.index(item)
        points, out = None, {}
        for row in reader:
            if row[0].strip() == "Points Possible":
                points = float(row[col])
                continue
            ident = row[1].strip() or row[2].strip() or row[3].strip()
            assert ident, row
            assert ident not in out, ident
            score = float(row[col])
            assert points is not None and 0 <= score <= points, row
            out[ident] = score
    return out, points


if __name__ == "__main__":
    moodle_path, canvas_path, item = sys.argv[1:4]
    scores, points = canvas(canvas_path, item)
    print(json.dumps({"moodle": moodle(moodle_path, item), "canvas": scores, "points": points}))
