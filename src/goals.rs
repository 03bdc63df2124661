//! Possible goals of a vehicle and their goal types.
