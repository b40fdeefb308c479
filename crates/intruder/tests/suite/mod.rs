mod active_region;
mod end_to_end;
mod extremes;
mod fast_impact;
mod golden;
mod owned_bed;
mod validation;
