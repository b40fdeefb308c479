mod files;
mod from_file;
mod fuzz;
mod rattlers;
mod regression_frictional_restart;
mod resume;
mod settling;
mod tiling;
