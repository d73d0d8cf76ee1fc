#!/usr/bin/env bash
# pipefail_self_test.sh: check_pipefail.sh on the known-bad bad_pipefail.sh.in must fail and name
# exactly its lines 5, 6 and 7 (and not the process substitution of line 4 or the awk of line 8).
set -uo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$(bash "$here/check_pipefail.sh" "$here/bad_pipefail.sh.in")
status=$?
echo "$out"
lines=$(echo "$out" | cut -d: -f2 | paste -sd, -)
if [ "$status" -ne 1 ] || [ "$lines" != 5,6,7 ]; then
  echo "pipefail_self_test: expected exit 1 naming lines 5,6,7; got exit $status naming '$lines'" >&2
  exit 1
fi
echo "pipefail_self_test: ok"
