#!/bin/sh
# Rebuild the tables of tables/tables.list.
# usage: tables/regenerate.sh [UMBRA_EXE [OUTPUT_DIR]]   (run from the source tree)
set -eu
exe=${1:-umbra}
out=${2:-tables}
grep -v '^#' tables/tables.list | grep -v '^[[:space:]]*$' | while read -r name mesh opts; do
	# shellcheck disable=SC2086
	"$exe" tables "$mesh" $opts --quiet -o "$out/$name"
	echo "$out/$name"
done
