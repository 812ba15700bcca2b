"""Read a bed's thermo (step time atoms ke vmax) from log.liggghts: the drop's peak KE, when KE fell
below 1e-8 J, and the longest stretch of thermo lines whose vmax stays within 5% of its start."""
import sys

for path in sys.argv[1:]:
    rows = []
    for line in open(path):
        f = line.split()
        if len(f) == 5 and f[0].isdigit():
            try:
                rows.append((int(f[0]), float(f[1]), float(f[3]), float(f[4])))
            except ValueError:
                continue
    peak = max(rows, key=lambda r: r[2])
    landed = next(r for r in rows if r[0] > peak[0] and r[2] < 1e-8)
    best, i = (0, 0, 0, 0.0), 0
    while i < len(rows):
        j = i
        while j + 1 < len(rows) and rows[i][3] > 1e-6 and abs(rows[j + 1][3] / rows[i][3] - 1) < 0.05:
            j += 1
        if rows[j][0] - rows[i][0] > best[0]:
            best = (rows[j][0] - rows[i][0], rows[i][0], rows[j][0], rows[i][3])
        i = j + 1
    print(f"{path}: last step {rows[-1][0]}; KE peak {peak[2]:.3g} J at {peak[1]:.4f} s; KE < 1e-8 J from "
          f"{landed[1]:.4f} s (step {landed[0]}); longest vmax plateau (within 5%): {best[0]} steps "
          f"({best[1]}-{best[2]}) at {best[3]:.3g} m/s")
