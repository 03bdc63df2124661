#!/bin/sh
# Regenerates every sumo_nets/<name>/<name>.net.xml from its plain-XML sources with the
# netconvert options in its scenario.toml (the pinned SUMO 1.28.0: $SUMO_HOME/bin/netconvert or
# ~/.cache/grit-sumo/eclipse-sumo-1.28.0/sumo/bin/netconvert). Without GRIT_REGEN_NETS the same
# test fails when a committed net is stale. Also regenerates the default demand
# sumo_nets/<name>/<name>.rou.xml from [source.demand] and the arms in scenario.toml.
set -e
cd "$(dirname "$0")/.."
GRIT_REGEN_NETS=1 cargo test --test scenarios_nets committed_nets_are_up_to_date -- --nocapture
GRIT_REGEN_NETS=1 cargo test --test scenarios_demand committed_default_demand_is_up_to_date -- --nocapture
