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
/// The largest `max N` of `regions(...)`: a region's instance reads all its cells.
pub const MAX_REGION: u32 = 1_000_000;
/// The largest multiple of a count in a comparison (`3 * count(...)`): a count
/// of k cells taken c times is lowered as a counter over c·k inputs.
pub const MAX_COEFFICIENT: i64 = 1000;
