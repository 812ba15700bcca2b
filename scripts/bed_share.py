"""Project the beds' share of `make sweep`'s LIGGGHTS CPU: the measured dun2022 workspace's beds and
impacts (status.json cpu_time_s), its base beds and dry relaxations replaced by the new ones' means."""
import json
import os
import statistics as st
import sys

clone, new_ws, method = sys.argv[1], sys.argv[2], sys.argv[3]
def stage(ws, b):
    p = json.load(open(f"{ws}/beds/{b}/statepoint.json"))
    if not p.get("parent_bed_id"):
        kind = "base"
    else:
        kind = "wet" if p["point"]["liquid"]["moisture"] > 0 else "relax"
    bed = p["point"]["bed"]
    if kind != "base":
        bed = json.load(open(f"{ws}/beds/{p['parent_bed_id']}/statepoint.json"))["point"]["bed"]
    return kind, f"{bed.get('cooling_drag', 'all')}/{float(bed.get('drop_time_factor', 2.0)):g}"
def cpu(ws, kind, b):
    s = json.load(open(f"{ws}/{kind}/{b}/status.json"))
    return s.get("cpu_time_s") if s.get("state") == "done" else None
cur = {"base": [], "relax": [], "wet": []}
for b in os.listdir(f"{clone}/beds"):
    cur[stage(clone, b)[0]].append(cpu(clone, "beds", b))
imp = [cpu(clone, "impacts", i) for i in os.listdir(f"{clone}/impacts")]
new = {"base": [], "relax": []}
for b in os.listdir(f"{new_ws}/beds"):
    k, m = stage(new_ws, b)
    c = cpu(new_ws, "beds", b)
    if m == method and k in new and c is not None:
        new[k].append(c)
beds_now = sum(map(sum, cur.values()))
beds_new = 5 * st.mean(new["base"]) + 5 * st.mean(new["relax"]) + sum(cur["wet"])
print(f"current: beds {beds_now:.0f} s (base {sum(cur['base']):.0f}, relax {sum(cur['relax']):.0f}, wet "
      f"{sum(cur['wet']):.0f}), impacts {sum(imp):.0f} s (n={len(imp)}): beds {beds_now / (beds_now + sum(imp)):.1%}")
print(f"{method}: base {st.mean(new['base']):.1f} s (n={len(new['base'])}), relax {st.mean(new['relax']):.1f} s "
      f"(n={len(new['relax'])}); projected beds {beds_new:.0f} s: {beds_new / (beds_new + sum(imp)):.1%} of "
      f"{beds_new + sum(imp):.0f} s")
