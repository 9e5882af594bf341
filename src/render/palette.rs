//! The paper's colours, the one palette of every picture and of the PNG map format.

use crate::map::State;

/// The paper's colour of a state: black o, white e, grey Θ, red ∅.
pub const fn colour(s: State) -> [u8; 3] {
    match s {
        State::Empty => [255, 255, 255],
        State::Occupied => [0, 0, 0],
        State::Unknown => [128, 128, 128],
        State::Conflict => [255, 0, 0],
    }
}

/// The state of a paper colour, if it is one.
pub fn state_of_colour(rgb: [u8; 3]) -> Option<State> {
    State::ALL.into_iter().find(|s| colour(*s) == rgb)
}
