#!/usr/bin/env bash
# check_pipefail.sh FILE...: in a shell script that sets `pipefail`, a pipeline whose last command
# stops reading early (`| head`, `| grep -q`, `| grep -m N`) fails at random: the writer dies of
# SIGPIPE when it writes after the reader has gone, and pipefail makes that the pipeline's status
# (the dist stage failed so on `ldd --version | head -1`). Such a pipeline is allowed only inside a
# process substitution `< <(...)` (on its line, or continued from a line ending in `< <(`), whose
# status nobody reads.
# Prints each offending line as FILE:LINE: TEXT and exits 1 when there is one.
#   bash check_pipefail.sh --tree DIR     every *.sh under DIR but build trees (layers.scripts_pipefail)
set -euo pipefail
files=("$@")
if [ "${1:-}" = --tree ]; then
  mapfile -t files < <(find "$2" -name '*.sh' -not -path "$2/build*" -not -path '*/.git/*' | sort)
  [ ${#files[@]} -gt 0 ] || { echo "check_pipefail: no *.sh under $2" >&2; exit 2; }
fi
status=0
for f in "${files[@]}"; do
  grep -q 'pipefail' "$f" || continue
  awk -v file="$f" '
    /(^|[^|])\|[[:space:]]*(head|grep[[:space:]]+-[A-Za-z]*[qm])/ && $0 !~ /^[[:space:]]*#/ {
      if (index($0, "< <(") == 0 && prev !~ /< <\($/) { print file ":" NR ": " $0; bad = 1 }
    }
    { prev = $0 }
    END { exit bad }' "$f" || status=1
done
exit $status
