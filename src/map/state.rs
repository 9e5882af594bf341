//! The four categorical cell states, encoded as subsets of Θ = {e, o}.

use std::fmt;

/// A categorical cell state: a subset of Θ = {e, o} as a 2-bit mask
/// (bit 0 = "empty possible", bit 1 = "occupied possible"), so that set
/// intersection is bitwise AND (SEMANTICS §1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum State {
    /// ∅: the sources contradict each other.
    Conflict = 0b00,
    /// {e}: free space.
    Empty = 0b01,
    /// {o}: an obstacle.
    Occupied = 0b10,
    /// Θ: nothing is known.
    Unknown = 0b11,
}

impl State {
    /// All states in mask order ∅, e, o, Θ.
    pub const ALL: [State; 4] = [State::Conflict, State::Empty, State::Occupied, State::Unknown];

    /// The 2-bit subset mask.
    pub const fn mask(self) -> u8 {
        self as u8
    }

    /// The state with the given mask (only the low two bits are read).
    pub const fn from_mask(mask: u8) -> State {
        match mask & 0b11 {
            0b00 => State::Conflict,
            0b01 => State::Empty,
            0b10 => State::Occupied,
            _ => State::Unknown,
        }
    }

    /// Fixed cells (e or o) are constants of the optimisation problem.
    pub const fn is_fixed(self) -> bool {
        matches!(self, State::Empty | State::Occupied)
    }

    /// Uncertain cells (Θ or ∅) get an assumed state (SEMANTICS §3).
    pub const fn is_uncertain(self) -> bool {
        !self.is_fixed()
    }

    /// The character of the text `.map` format.
    pub const fn to_char(self) -> char {
        match self {
            State::Empty => '.',
            State::Occupied => '#',
            State::Unknown => '?',
            State::Conflict => '!',
        }
    }

    /// Parses a character of the text `.map` format.
    pub const fn from_char(c: char) -> Option<State> {
        match c {
            '.' => Some(State::Empty),
            '#' => Some(State::Occupied),
            '?' => Some(State::Unknown),
            '!' => Some(State::Conflict),
            _ => None,
        }
    }

    /// The keyword used by the rule language and in messages.
    pub const fn name(self) -> &'static str {
        match self {
            State::Empty => "empty",
            State::Occupied => "occupied",
            State::Unknown => "unknown",
            State::Conflict => "conflict",
        }
    }

    /// Parses a rule-language keyword.
    pub fn from_name(name: &str) -> Option<State> {
        State::ALL.into_iter().find(|s| s.name() == name)
    }
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl serde::Serialize for State {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// A set of states, as a 4-bit set indexed by state mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct StateSet(u8);

impl StateSet {
    /// The set of no state.
    pub const EMPTY: StateSet = StateSet(0);
    /// All four states (`any` in rules).
    pub const ALL: StateSet = StateSet(0b1111);
    /// {unknown, conflict}: the cells the optimisation decides.
    pub const UNCERTAIN: StateSet = StateSet((1 << 0) | (1 << 3));
    /// {empty, occupied}: the cells the fused map already decides.
    pub const FIXED: StateSet = StateSet((1 << 1) | (1 << 2));

    /// The set of just `s`.
    pub const fn single(s: State) -> StateSet {
        StateSet(1 << s.mask())
    }

    /// Whether `s` is in the set.
    pub const fn contains(self, s: State) -> bool {
        self.0 & (1 << s.mask()) != 0
    }

    /// The set with `s` added.
    pub const fn with(self, s: State) -> StateSet {
        StateSet(self.0 | (1 << s.mask()))
    }

    /// The states in either set.
    pub const fn union(self, other: StateSet) -> StateSet {
        StateSet(self.0 | other.0)
    }

    /// The states of the four that are not in the set.
    pub const fn complement(self) -> StateSet {
        StateSet(!self.0 & 0b1111)
    }

    /// The 4-bit representation: bit `s.mask()` is set for each member `s` (∅ bit 0, e bit 1, o bit 2, Θ bit 3).
    pub const fn bits(self) -> u8 {
        self.0
    }

    /// The set with the 4-bit representation `bits` (see [`StateSet::bits`]); higher bits are ignored.
    pub const fn from_bits(bits: u8) -> StateSet {
        StateSet(bits & 0b1111)
    }

    /// True when the set holds no state.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Number of states in the set, 0 to 4.
    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }

    /// The members, in mask order ∅, e, o, Θ.
    pub fn iter(self) -> impl Iterator<Item = State> {
        State::ALL.into_iter().filter(move |s| self.contains(*s))
    }
}

impl FromIterator<State> for StateSet {
    fn from_iter<I: IntoIterator<Item = State>>(iter: I) -> Self {
        iter.into_iter().fold(StateSet::EMPTY, StateSet::with)
    }
}

impl fmt::Display for StateSet {
    /// `empty`, or the states in braces, in mask order: `{conflict, unknown}`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = self.iter().map(State::name).collect();
        if names.len() == 1 {
            f.write_str(names[0])
        } else {
            write!(f, "{{{}}}", names.join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_intersect_like_sets() {
        assert_eq!(State::Empty.mask() & State::Occupied.mask(), State::Conflict.mask());
        assert_eq!(State::Unknown.mask() & State::Empty.mask(), State::Empty.mask());
        for s in State::ALL {
            assert_eq!(State::from_mask(s.mask()), s);
            assert_eq!(State::from_char(s.to_char()), Some(s));
            assert_eq!(State::from_name(s.name()), Some(s));
        }
    }

    #[test]
    fn state_sets() {
        assert!(StateSet::UNCERTAIN.contains(State::Unknown));
        assert!(StateSet::UNCERTAIN.contains(State::Conflict));
        assert!(!StateSet::UNCERTAIN.contains(State::Empty));
        assert_eq!(StateSet::UNCERTAIN.complement(), StateSet::FIXED);
        assert_eq!(StateSet::UNCERTAIN.to_string(), "{conflict, unknown}");
        assert_eq!(StateSet::single(State::Empty).to_string(), "empty");
    }
}
