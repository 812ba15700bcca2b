"""Steps per stage of a base bed's deck from its log.liggghts: the drop (the first run), the cooling
(until `unfix cool`) and the quiet check (after it)."""
import sys

for path in sys.argv[1:]:
    last, marks = 0, {}
    for line in open(path):
        f = line.split()
        if len(f) == 5 and f[0].isdigit():
            last = int(f[0])
        elif line.startswith("fix cool") and "cool_start" not in marks:
            marks["cool_start"] = last
        elif line.startswith("unfix cool"):
            marks["cool_end"] = last
    s, e = marks.get("cool_start", 0), marks.get("cool_end", last)
    print(f"{path}: drop {s}, cooling {e - s}, quiet {last - e}, total {last}")
