//! The lift-force experiment: models (Eq. 3, 5–7, 28–33), the intruder's radical Voronoi
//! volume, the statistics of the tether force (honest SEs, propagation, York fits, seed
//! combination), and the sweep over intruder sizes, densities, angles and heights.

pub mod delta_p;
pub mod density_fit;
pub mod experiment;
pub mod intruder_cell;
pub mod models;
pub mod propagate;
pub mod seed_points;
pub mod seeds;
pub mod voronoi;
pub mod window;
pub mod york;
