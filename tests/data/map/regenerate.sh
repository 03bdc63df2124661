#!/usr/bin/env bash
# Regenerates every tests/data/map/<name>/<name>.net.xml from its plain-XML sources with the
# pinned SUMO netconvert. Options per fixture are in <name>/netconvert.args (one per line).
# tests/map_sumo.rs checks that the committed nets are up to date with their sources.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
nc="${GRIT_NETCONVERT:-}"
if [[ -z "$nc" ]]; then
    for c in "${SUMO_HOME:+$SUMO_HOME/bin/netconvert}" "$HOME/.cache/grit-sumo/eclipse-sumo-1.28.0/sumo/bin/netconvert"; do
        if [[ -n "$c" && -x "$c" ]]; then nc="$c"; break; fi
    done
fi
[[ -n "$nc" ]] || nc="$(command -v netconvert)" || { echo "netconvert not found (set GRIT_NETCONVERT or SUMO_HOME)" >&2; exit 1; }
export SUMO_HOME="$(cd "$(dirname "$nc")/.." && pwd)"
for dir in "$here"/*/; do
    name="$(basename "$dir")"
    [[ -f "$dir/$name.nod.xml" ]] || continue
    args=(-n "$name.nod.xml" -e "$name.edg.xml")
    [[ -f "$dir/$name.con.xml" ]] && args+=(-x "$name.con.xml")
    mapfile -t extra < "$dir/netconvert.args"
    (cd "$dir" && "$nc" "${args[@]}" "${extra[@]}" --no-warnings -o "$name.net.xml")
    echo "regenerated $name/$name.net.xml"
done
