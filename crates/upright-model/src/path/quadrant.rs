//! A wrap object's `quadrant`: the side of the object a path may wrap over.

/// Which side of a wrap object a path may wrap over, in the object's own frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quadrant {
    /// `all`: either side (the path takes the shorter way round).
    All,
    /// `+x`, `-y`, ...: only the side where the coordinate `axis` (0 = x, 1 = y, 2 = z)
    /// has the sign `positive`.
    Side {
        /// Axis index (0, 1, 2 for x, y, z).
        axis: usize,
        /// True for the positive side.
        positive: bool,
    },
}

/// The spellings [`Quadrant::parse`] accepts, for messages.
pub const ACCEPTED: &str = "all, x, +x, -x, y, +y, -y, z, +z or -z (either case)";

impl Quadrant {
    /// From OpenSim's text: `all` (also `ALL`, `All`, and `Unassigned`, OpenSim's default),
    /// or an axis `x`, `y`, `z` (either case) with an optional `+` or `-`. `None` for
    /// anything else.
    pub fn parse(text: &str) -> Option<Self> {
        match text {
            "all" | "ALL" | "All" | "Unassigned" => return Some(Quadrant::All),
            _ => {}
        }
        let (positive, rest) = match text.as_bytes().first() {
            Some(b'-') => (false, &text[1..]),
            Some(b'+') => (true, &text[1..]),
            _ => (true, text),
        };
        let axis = match rest {
            "x" | "X" => 0,
            "y" | "Y" => 1,
            "z" | "Z" => 2,
            _ => return None,
        };
        Some(Quadrant::Side { axis, positive })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spellings() {
        assert_eq!(Quadrant::parse("all"), Some(Quadrant::All));
        assert_eq!(Quadrant::parse("Unassigned"), Some(Quadrant::All));
        let neg_x = Quadrant::Side {
            axis: 0,
            positive: false,
        };
        assert_eq!(Quadrant::parse("-x"), Some(neg_x));
        assert_eq!(Quadrant::parse("-X"), Some(neg_x));
        let pos_y = Quadrant::Side {
            axis: 1,
            positive: true,
        };
        assert_eq!(Quadrant::parse("y"), Some(pos_y));
        assert_eq!(Quadrant::parse("+Y"), Some(pos_y));
        for bad in ["", "+", "xy", "-w", "al", "--x", " x"] {
            assert_eq!(Quadrant::parse(bad), None, "{bad:?}");
        }
    }
}
