#!/usr/bin/env bash
# Mesh-versus-raster volumes, element counts, time and peak memory of `slidewave prep` on
# the real-terrain cases at several element sizes (the acceptance figures of issue 5).
# Runs outside CI (a 10 m Vajont mesh takes minutes and gigabytes):
#
#   bench/preproc/prep_scaling.sh [BUILD_DIR] [CASE:SIZE ...]
#   bench/preproc/prep_scaling.sh build vajont:40 vajont:20 tujunga:40 tujunga:20 vajont:10
#
# Each run uses cases/CASE/case.toml with [mesh] size, landslide and water sizes = SIZE and
# terrain size = 2 SIZE, in BUILD_DIR/bench_preproc/CASE-SIZE/. One table line per run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
shift || true
runs=("$@")
[ ${#runs[@]} -eq 0 ] && runs=(vajont:40 vajont:20 tujunga:40 tujunga:20)
slidewave="$build/cli/slidewave"

printf "%-8s %5s %12s %12s %8s %12s %12s %8s %10s %10s %8s %9s %8s\n" case size slide_mesh slide_raster "diff%" \
  water_mesh water_raster "diff%" slide_tets water_tets "rms_m" "time_s" "peak_MB"
for run in "${runs[@]}"; do
  case_name="${run%%:*}" size="${run##*:}"
  dir="$build/bench_preproc/$case_name-$size"
  mkdir -p "$dir"
  # Same case, sizes replaced, input paths made absolute (the case lives elsewhere now).
  sed -e "s|^size = .*|size = $size|" -e "s|^landslide = .*|landslide = $size|" -e "s|^water = .*|water = $size|" \
      -e "s|^terrain = .*|terrain = $((2 * size))|" -e "s|\"\.\./\.\./|\"$root/|g" \
      "$root/cases/$case_name/case.toml" > "$dir/case.toml"
  if ! /usr/bin/time -v -o "$dir/time.txt" "$slidewave" prep "$dir/case.toml" --overwrite > "$dir/prep.log" 2>&1; then
    echo "$case_name $size: prep failed, see $dir/prep.log and $dir/time.txt"
    continue
  fi
  /usr/bin/python3 - "$dir" "$case_name" "$size" <<'PY'
import json, re, sys
d, name, size = sys.argv[1:4]
r = json.load(open(f"{d}/build/prep_report.json"))
t = open(f"{d}/time.txt").read()
wall = t.split("Elapsed (wall clock) time (h:mm:ss or m:ss): ")[1].split()[0].split(":")
seconds = sum(float(x) * 60 ** i for i, x in enumerate(reversed(wall)))
peak = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) / 1024
groups = {g["name"]: g for g in r["mesh"]["physical_groups"]}
v = r["volumes"]
w = v.get("water", {"mesh": 0, "raster": 0, "relative_difference_percent": 0})
print(f"{name:<8} {size:>5} {v['landslide']['mesh']:12.4e} {v['landslide']['raster']:12.4e} "
      f"{v['landslide']['relative_difference_percent']:+8.3f} {w['mesh']:12.4e} {w['raster']:12.4e} "
      f"{w['relative_difference_percent']:+8.3f} {groups['landslide']['elements']:10d} "
      f"{groups.get('water', {'elements': 0})['elements']:10d} {r['elevation_error']['rms']:8.2f} {seconds:9.1f} {peak:8.0f}")
PY
done
