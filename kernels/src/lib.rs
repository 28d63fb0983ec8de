//! # beatsim-kernels
//!
//! `no_std`, allocation-free numeric kernels on slices for beatsim.
#![no_std]
#![deny(missing_docs)]
