# Sourced by the device call scripts. run_files DIR...: the files of each run folder that a later call needs to
# continue it (checkpoints, series, profiles, logs, the frame index) and, of its frames, only the last one; one path
# a line, for tar -T.
run_files() {
  local d last
  for d in "$@"; do
    [ -d "$d" ] || continue
    find "$d" -type f ! -name 'frames_*.h5'
    last=$(find "$d" -maxdepth 1 -name 'frames_*.h5' | sort | tail -1)
    [ -n "$last" ] && echo "$last"
  done
}
