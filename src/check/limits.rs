//! Size limits on patterns and families, so that grounding stays tractable
//! and typos such as `moore(100)` are caught before they cost hours.

/// Largest radius of `moore(r)` and `vonneumann(r)`.
pub const MAX_RADIUS: u32 = 50;
/// Largest side of a `rect(w, h)` pattern (a radius-50 square).
pub const MAX_RECT_SIDE: u32 = 101;
/// Largest offset in `rect(w, h) at (dx, dy)`.
pub const MAX_OFFSET: i64 = 1000;
/// Longest window of `lines(L)`.
pub const MAX_LINE: u32 = 1000;
/// Largest side of a `rects(w, h)` family (each cell is in w·h windows of w·h cells).
pub const MAX_RECTS_SIDE: u32 = 32;
/// Largest side of a stencil drawing.
pub const MAX_STENCIL_SIDE: u32 = 64;
