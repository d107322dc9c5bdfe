#!/usr/bin/env bash
# Trains GANimator (the public PyTorch code, through ../shared/ganimator's harness) on the quality
# bench's clips and lays its outputs out for `cargo bench --bench quality -- engine=files results=DIR`:
#   DIR/CLIP/seed-S/long-K.bvh   2x samples as GANimator ships them (after its foot-contact IK)
#   DIR/CLIP/seed-S/raw-K.bvh    the same samples before the IK
#   DIR/CLIP/seed-S/short-K.bvh  0.5x samples
#   DIR/CLIP/seed-S/floor.bvh    its reconstruction of the clip from its z*
#   DIR/CLIP/seed-S/train_cpu_s  CPU seconds of the training process
#   DIR/hop/original.bvh         the hop with CMU's standard joint names, which GANimator knows
#   DIR/jump/original.bvh        the jump turned Y-up: GANimator takes Y for height
#
# usage: GANIMATOR_SRC=<git dir of PeizhuoLi/ganimator> scripts/ganimator-results.sh DIR SEED [CLIP...]
#   CLIPs: walk dance hop jump (default all four); GANIMATOR_ITERS: iterations per stage group (200)
# One thread, niced (the harness's defaults). A clip whose DIR/CLIP/seed-S/done exists is skipped.
set -euo pipefail
[[ $# -ge 2 ]] || { sed -n '2,13p' "$0" >&2; exit 2; }
out_root="$(mkdir -p "$1" && cd "$1" && pwd)"; seed="$2"; iters="${GANIMATOR_ITERS:-200}"; shift 2
clips=("$@"); [[ ${#clips[@]} -gt 0 ]] || clips=(walk dance hop jump)
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
shared="$here/../shared"
harness="$shared/ganimator"
python="${GANIMATOR_VENV:-$HOME/.cache/ganimator-venv}/bin/python"
export GANIMATOR_SEED="$seed" GANIMATOR_THREADS=1
: "${GANIMATOR_SRC:?set GANIMATOR_SRC to a git dir of PeizhuoLi/ganimator}"

# GANimator picks a skeleton from its database by joint names. The FAIR jump's spine has four
# joints where the Mixamo entry has three, so its reduction cuts the neck loose; GANimator's way
# for a new skeleton is a database entry, added here at import time (nothing of it is edited).
hooks="$(mktemp -d)"; trap 'rm -rf "$hooks"' EXIT
cat > "$hooks/sitecustomize.py" <<'EOF'
import importlib.abc, importlib.machinery, sys

FAIR = ['Hips', 'Spine', 'Spine1', 'Spine2', 'Spine3', 'Neck', 'Head',
        'RightShoulder', 'RightArm', 'RightForeArm', 'RightHand',
        'LeftShoulder', 'LeftArm', 'LeftForeArm', 'LeftHand',
        'RightUpLeg', 'RightLeg', 'RightFoot', 'RightToeBase',
        'LeftUpLeg', 'LeftLeg', 'LeftFoot', 'LeftToeBase']

class AddFairSkeleton(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name != 'bvh.skeleton_database':
            return None
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        run = spec.loader.exec_module
        def exec_module(module):
            run(module)
            db = module.SkeletonDatabase
            db.names = db.names + ['Fair']
            db.corps_names = db.corps_names + [FAIR]
            db.contact_names = db.contact_names + [['LeftToeBase', 'RightToeBase', 'LeftFoot', 'RightFoot']]
            # Its unit is about 3.2 cm: Mixamo's 0.018 m per frame.
            db.contact_thresholds = db.contact_thresholds + [0.5]
        spec.loader.exec_module = exec_module
        return spec

sys.meta_path.insert(0, AddFairSkeleton())
EOF

# The 3ds Max names of the hop's CMU capture, renamed to CMU's own (GANimator's 'Xia' entry).
cmu_names() {
  awk 'BEGIN {
    n = split("LeftHip:LeftUpLeg LeftKnee:LeftLeg LeftAnkle:LeftFoot LeftToe:LeftToeBase " \
      "RightHip:RightUpLeg RightKnee:RightLeg RightAnkle:RightFoot RightToe:RightToeBase " \
      "lowerback:LowerBack Chest:Spine Chest2:Spine1 lowerneck:Neck Neck:Neck1 " \
      "LeftCollar:LeftShoulder LeftShoulder:LeftArm LeftElbow:LeftForeArm LeftWrist:LeftHand " \
      "lhand:LeftFingerBase LFingers:LeftHandIndex1 RightCollar:RightShoulder RightShoulder:RightArm " \
      "RightElbow:RightForeArm RightWrist:RightHand rhand:RightFingerBase RFingers:RightHandIndex1", pairs, " ")
    for (i = 1; i <= n; i++) { split(pairs[i], p, ":"); to[p[1]] = p[2] } }
    { name = $2; sub(/\r$/, "", name) }
    $1 == "JOINT" && (name in to) { sub(name, to[name]) }
    { print }' "$1"
}

# The FAIR jump is Z-up; GANimator keeps Y as the root's height and integrates the other two as
# velocities, so it is given the clip turned -90° about X (root position and rotation only).
y_up() {
  "$python" - "$1" "$2" <<'EOF'
import re, sys
from scipy.spatial.transform import Rotation
source, target = sys.argv[1:]
head, motion = open(source).read().split('MOTION', 1)
lines = motion.strip('\r\n').splitlines()
channels = re.search(r'ROOT[^{]*\{[^C]*CHANNELS\s+6\s+([^\r\n]+)', head).group(1).split()
position = [channels.index(c) for c in ('Xposition', 'Yposition', 'Zposition')]
rotation = [i for i, c in enumerate(channels) if c.endswith('rotation')]
order = ''.join(channels[i][0] for i in rotation)
turn = Rotation.from_euler('X', -90, degrees=True)
rows = []
for line in filter(str.strip, lines[2:]):
    values = [float(v) for v in line.split()]
    for i, v in zip(position, turn.apply([values[i] for i in position])):
        values[i] = v
    turned = turn * Rotation.from_euler(order, [values[i] for i in rotation], degrees=True)
    for i, v in zip(rotation, turned.as_euler(order, degrees=True)):
        values[i] = v
    rows.append(' '.join(f'{v:.6f}' for v in values))
open(target, 'w').write(head + 'MOTION\n' + '\n'.join(lines[:2] + rows) + '\n')
EOF
}

# A copy of GANimator's BVH with the frame time it trained at (its writer puts 1).
with_frame_time() { sed "0,/Frame Time:.*/s//Frame Time: $3/" "$1" > "$2"; }

for clip in "${clips[@]}"; do
  case $clip in
    walk) bvh="$shared/bvh/cmu_12_01_walk_pybvh.bvh" ;;
    dance) bvh="$shared/bvh/rokoko_jesse_dance.bvh" ;;
    jump)
      bvh="$out_root/jump/original.bvh"; mkdir -p "$out_root/jump"
      y_up "$shared/bvh/fair1_jumping.bvh" "$bvh" ;;
    hop)
      bvh="$out_root/hop/original.bvh"; mkdir -p "$out_root/hop"
      cmu_names "$shared/bvh/cmu_131_03_3dsmax_friendly.bvh" > "$bvh" ;;
    *) echo "unknown clip $clip (walk, dance, hop, jump)" >&2; exit 2 ;;
  esac
  out="$out_root/$clip/seed-$seed"; work="$out_root/work/$clip-$seed"
  [[ -f $out/done ]] && continue
  rm -rf "$out" "$work"; mkdir -p "$out" "$work"
  hook=(); [[ $clip == jump ]] && hook=(env "PYTHONPATH=$hooks")
  # Training only: the demos below draw every sample, and each writes the reconstruction too.
  "${hook[@]}" env GANIMATOR_WORK="$work" "$harness/run.sh" "$bvh" "$iters" > "$work.log" 2>&1 \
    || { tail -20 "$work.log" >&2; exit 1; }
  fps=$(sed -n 's/^ganimator_train_fps=//p' "$work.log")
  frame_time=$(awk -v f="$fps" 'BEGIN { printf "%.8f", 1 / f }')
  awk -F': ' '/User time/ {u = $2} /System time/ {s = $2} END {print u + s}' "$work/train.time" > "$out/train_cpu_s"
  frames=$("$python" -c "import json, sys; print(json.load(open(sys.argv[1]))['levels'][-1])" "$work/model/harness_train.json")
  for k in 1 2 3 4; do
    for kind in long short; do
      if [[ $kind == long ]]; then length=$((2 * frames)); else length=$((frames / 2)); fi
      "${hook[@]}" nice -n 19 "$python" "$harness/ganimator_driver.py" --src "$work/src" --seed "$((100 * seed + k))" \
        demo --save_path "$work/model" --target_length "$length" >> "$work.demo.log" 2>&1 \
        || { tail -20 "$work.demo.log" >&2; exit 1; }
      with_frame_time "$work/model/bvh/result_fixed.bvh" "$out/$kind-$k.bvh" "$frame_time"
      if [[ $kind == long ]]; then with_frame_time "$work/model/bvh/result.bvh" "$out/raw-$k.bvh" "$frame_time"; fi
    done
  done
  with_frame_time "$work/model/bvh/rec_0.bvh" "$out/floor.bvh" "$frame_time"
  touch "$out/done"
  echo "$clip seed $seed: $(cat "$out/train_cpu_s") CPU s of training"
done
