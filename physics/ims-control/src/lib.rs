#![no_std]
//! placeholder until the control law lands
