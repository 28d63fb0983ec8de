//! Shooting and bouncing rays (SBR): specular paths found by rays launched
//! on a deterministic lattice and refined exactly, and the physical-optics
//! scattering of finite objects by SBR-PO ray tubes.
//!
//! # Specular paths ([`trace_specular`])
//! Rays leave the transmitter along the points of an `N`-point spherical
//! Fibonacci lattice ([`fibonacci_direction`]; optionally only those in a
//! [`LaunchCone`]) and reflect specularly off the planar faces
//! ([`planar_faces`](crate::image::planar_faces)) they meet, up to
//! [`SbrOptions::max_bounces`] times or [`SbrOptions::max_length_m`] of
//! travel; a ray that meets the back of a face stops. Every segment after
//! the first bounce is tested against a *reception sphere* around the
//! receiver of radius `ℓ·δ + ε`, `ℓ` the unfolded length at the segment's
//! point nearest to the receiver and `δ = √(4π/N)` the lattice spacing
//! ([`lattice_spacing_rad`], a bound on the angle from any direction to
//! the nearest lattice point, [`COVERING_FACTOR`]). In the unfolded frame a
//! path is a straight line from the transmitter to the receiver's image at
//! distance `L`; the lattice ray nearest to its departure direction makes
//! an angle of at most `δ` with it and, while it meets the same faces,
//! passes within `L·sin δ ≤ L·δ` of the image: it is received. The sphere
//! grows with `ℓ` so that the rule holds at every length; the
//! [`SbrOptions`] density rule picks `N` so that `δ·max_length_m ≤
//! resolution_m`.
//!
//! A received segment records the face sequence of the ray so far.
//! Neighbouring rays record the same sequence: the sequences are merged,
//! and each is then refined by the image construction of the image method
//! (the source mirrored through the sequence, the reflection points found
//! backwards from the receiver, checked inside their faces, on the
//! reflecting sides and visible), so every reported path is exact and is
//! the image method's [`SpecularPath`](crate::SpecularPath) for that
//! sequence. A refined path through an edge where faces meet is also tried
//! with the two faces in the other order, and sequences of one path
//! (same image, same composed reflection) are reported once, with the
//! lexicographically first sequence — the image method's choice.
//!
//! # Physical optics ([`PoObject`])
//! See [`po`].

mod lattice;
mod options;
pub mod po;
mod specular;

pub use lattice::{COVERING_FACTOR, LaunchCone, fibonacci_direction, lattice_spacing_rad};
pub use options::{MAX_BOUNCES, SbrOptions};
pub use po::{PoObject, PoOptions, PoTrace};
pub use specular::{SbrCounts, SbrLegs, SbrTraced, specular_legs, trace_specular};
