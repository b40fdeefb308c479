mod blocks;
mod history;
mod lammps_table;
mod properties;
mod restitution;
