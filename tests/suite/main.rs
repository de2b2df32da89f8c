//! The integration tests, as modules of one binary: one link of the library with
//! HDF5 and MPI in place of one per file (`cargo test --test suite NAME::` runs the
//! tests of one module). Each module names its reference at its top.

mod common;

mod calibrate;
mod case_files;
mod dem_contacts;
mod dem_cylinder;
mod dem_input;
mod dem_mindlin;
mod dem_parallel;
mod dem_periodic;
mod dem_restart;
mod dem_rolling;
mod dem_run;
mod dem_shapes;
mod dem_vtkhdf;
mod dlmfd_bouncing;
mod dlmfd_boundary_layer;
mod dlmfd_constraint;
mod dlmfd_free;
mod dlmfd_imposed;
mod dlmfd_insert;
mod dlmfd_pair;
mod dlmfd_periodic;
mod dlmfd_restart;
mod dlmfd_run;
mod dlmfd_sphere;
mod dlmfd_wall;
mod flow_beltrami;
mod flow_blowup;
mod flow_checks;
mod flow_hooks;
mod flow_run;
mod flow_validate;
mod flow_voidage;
mod io_checkpoint;
mod io_mpi;
mod io_vtkhdf;
mod multigrid;
mod octree_props;
mod run_restart;
mod run_threads;
mod study_records;
mod twel_bed;
