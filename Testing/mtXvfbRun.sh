#!/bin/sh
# Runs a command under its own Xvfb (xvfb-run -a), as every rendering test does.
#
# xvfb-run -a can hand the command a display it cannot connect to ("bad X server connection"),
# and then leaves its server behind: seen here when two test runs shared the machine (ctest's
# RESOURCE_LOCK serializes the displays of one run only) and after a killed run left its Xvfb.
# It can also end with status 5 ("problem while cleaning up temporary directory") in place of the
# command's status, when another server's cleanup races with its own. Only these two failures
# are retried, up to twice, each on a fresh server a second later (one retry was seen to land on a
# display that failed too, with ctest -j2 on 2 cores): any other result, pass or fail, is the command's own. Standard output and error stay apart (test discovery reads
# standard output).
out=$(mktemp) || exit 1
err=$(mktemp) || exit 1
attempt=1
while :; do
  xvfb-run -a -s "-screen 0 1280x1024x24" "$@" >"$out" 2>"$err"
  rc=$?
  if [ $rc -ne 0 ] && [ $attempt -le 2 ] && grep -q -e "bad X server connection" \
    -e "problem while cleaning up" "$out" "$err"; then
    echo "mtXvfbRun: the X server did not answer or did not clean up; running again on a fresh one" >&2
    attempt=$((attempt + 1))
    sleep 1
    continue
  fi
  cat "$out"
  cat "$err" >&2
  rm -f "$out" "$err"
  exit $rc
done
