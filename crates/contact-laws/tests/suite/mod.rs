mod blocks;
mod history;
mod lammps_table;
mod lanes;
mod properties;
mod restitution;
