#!/bin/sh
# Runs a command under its own Xvfb, as every rendering test does; exits with the command's
# status. Standard output and error stay apart (test discovery reads standard output).
#
# Not xvfb-run -a: it removes its temporary directory before it stops its server, so a cleanup
# that fails exits 5 in place of the command's status and leaves the server running (seen here
# under ctest -j2). Xvfb -displayfd picks a free display itself and writes its number once it
# accepts connections. A client can still be refused now and then ("bad X server connection",
# seen once in several hundred runs under ctest -j2, with either launcher): only that failure is
# retried, once, on a fresh server; any other result, pass or fail, is the command's own.
dir=$(mktemp -d) || exit 1
server=
stop() {
  if [ -n "$server" ]; then
    kill "$server" 2>/dev/null
    wait "$server" 2>/dev/null
  fi
  server=
}
trap 'stop; rm -rf "$dir"; exit 143' TERM
trap 'stop; rm -rf "$dir"; exit 130' INT
attempt=1
while :; do
  : >"$dir/display"
  Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$dir/display" 2>"$dir/xvfb.log" &
  server=$!
  waited=0
  while ! grep -q '[0-9]' "$dir/display" 2>/dev/null; do
    if ! kill -0 "$server" 2>/dev/null || [ $waited -ge 300 ]; then
      echo "mtXvfbRun: Xvfb did not start:" >&2
      cat "$dir/xvfb.log" >&2
      stop
      rm -rf "$dir"
      exit 1
    fi
    sleep 0.1
    waited=$((waited + 1))
  done
  DISPLAY=":$(head -n 1 "$dir/display")" "$@" >"$dir/out" 2>"$dir/err"
  rc=$?
  stop
  if [ $rc -ne 0 ] && [ $attempt -eq 1 ] && grep -q "bad X server connection" "$dir/out" "$dir/err"; then
    echo "mtXvfbRun: the X server did not answer; running again on a fresh one" >&2
    attempt=2
    continue
  fi
  cat "$dir/out"
  cat "$dir/err" >&2
  rm -rf "$dir"
  exit $rc
done
