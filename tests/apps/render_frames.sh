# Sourced: render_frames <sim> <source dir> <work dir> renders the frames a leader's camera sees
# standing in its lane on the oval, into <work dir>/frames (the camera of cyclops-truck's
# process tests, `--camera images:DIR`). Calls `fail` (the sourcing test's) on an error.
render_frames() {
  local sim=$1 src=$2 dir=$3
  cat >"$dir/frames.yaml" <<YAML
name: frames
duration_s: 1.2
track: $src/config/tracks/k_track_oval.yaml
start_s_m: 2.0
trucks: [{name: LV, id: 0}]
center: {schedule: [{t_s: 0, speed_mps: 0.0, gap_m: 1.2}]}
camera: {render: true, snapshots_s: [0.2, 0.4, 0.6, 0.8, 1.0]}
YAML
  "$sim" run "$dir/frames.yaml" --out "$dir/sim" >/dev/null || fail "rendering frames"
  mkdir -p "$dir/frames" && cp "$dir"/sim/camera_LV_*.png "$dir/frames/" || fail "no frames"
}
