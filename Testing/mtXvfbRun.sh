#!/bin/sh
# Runs a command under its own Xvfb, as every rendering test does; exits with the command's
# status. Standard output and error are the command's own (test discovery reads standard output).
#
# Not xvfb-run -a: it picks a display number by looking for lock files, so two runs at once can
# take the same number ("bad X server connection"), and it removes its temporary directory
# before it stops its server, so a cleanup that fails exits 5 in place of the command's status
# and leaves the server running (both seen here under ctest -j2). Xvfb -displayfd picks a free
# display itself, atomically, and writes its number once it accepts connections.
dir=$(mktemp -d) || exit 1
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$dir/display" 2>"$dir/xvfb.log" &
server=$!
stop() {
  kill "$server" 2>/dev/null
  wait "$server" 2>/dev/null
  rm -rf "$dir"
}
trap 'stop; exit 143' TERM
trap 'stop; exit 130' INT
waited=0
while ! grep -q '[0-9]' "$dir/display" 2>/dev/null; do
  if ! kill -0 "$server" 2>/dev/null || [ $waited -ge 300 ]; then
    echo "mtXvfbRun: Xvfb did not start:" >&2
    cat "$dir/xvfb.log" >&2
    stop
    exit 1
  fi
  sleep 0.1
  waited=$((waited + 1))
done
DISPLAY=":$(head -n 1 "$dir/display")" "$@"
rc=$?
stop
exit $rc
