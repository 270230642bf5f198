//! Types and constants the starting points and the solutions share. Not an exercise: edit the
//! files in `src/chNN/` instead, so the solutions keep compiling whatever you write there.

/// Why the 2D march of exercise ch01-2 stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The distance fell below `epsilon`: `t` is on the surface.
    Hit,
    /// `t` passed `max_distance`: nothing along the ray.
    Miss,
    /// `max_steps` distance evaluations were made without a hit or a miss.
    StepLimit,
}

/// The knobs of the 2D march (exercise ch01-2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct March2dSettings {
    /// A distance below this is a hit.
    pub epsilon: f32,
    /// Most distance evaluations along one ray.
    pub max_steps: u32,
    /// Past this `t` the ray is a miss.
    pub max_distance: f32,
}

/// What the 2D march returns: why it stopped, where, and after how many evaluations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct March2d {
    /// Why the march stopped.
    pub stop: Stop,
    /// Distance along the ray where it stopped.
    pub t: f32,
    /// Distance evaluations made.
    pub steps: u32,
}

/// Surface threshold of the shadow marches (exercises ch04-1 and ch04-2).
pub const SHADOW_EPSILON: f32 = 1e-3;

/// Step budget of the hard shadow march (exercise ch04-1).
pub const HARD_SHADOW_STEPS: u32 = 128;

/// Samples of the soft shadow march (exercise ch04-2).
pub const SOFT_SHADOW_STEPS: u32 = 64;

/// First sample of the soft shadow march, `t_min` (exercise ch04-2).
pub const SOFT_SHADOW_T_MIN: f32 = 0.01;

/// Shortest step of the soft shadow march (exercise ch04-2).
pub const SOFT_SHADOW_MIN_STEP: f32 = 0.005;
