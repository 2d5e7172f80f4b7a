//! placeholder until the physics lands
