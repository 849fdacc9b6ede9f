//! Stage "reliability" (thesis 3.2.3, Appendix A.2): is a placed box where the points say?
//!
//! The reliability factor is the share of a space's labelled points inside its placed box. When
//! it falls below the allowable ratio the box is moved back to the space's own bottom-left
//! corner with its measured size.

use super::placement::Placed;
use crate::geometry::Rect;

/// `inside / total`, 1 for an empty space.
pub fn ratio(inside: usize, total: usize) -> f64 {
    if total == 0 {
        1.0
    } else {
        inside as f64 / total as f64
    }
}

/// The placement, or the fallback to the space's own extents.
pub fn check(
    rect: Rect,
    inside: usize,
    total: usize,
    own: &Rect,
    inside_own: usize,
    allowable: f64,
    parent: usize,
) -> Placed {
    let r = ratio(inside, total);
    if r >= allowable {
        Placed {
            rect,
            reliability: r,
            fallback: false,
            parent: Some(parent),
        }
    } else {
        Placed {
            rect: *own,
            reliability: ratio(inside_own, total),
            fallback: true,
            parent: Some(parent),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn falls_back_below_the_allowable_ratio() {
        let own = Rect {
            x0: 1.0,
            y0: 1.0,
            x1: 2.0,
            y1: 2.0,
        };
        let placed = Rect {
            x0: 5.0,
            y0: 5.0,
            x1: 6.0,
            y1: 6.0,
        };
        let ok = check(placed, 96, 100, &own, 100, 0.95, 0);
        assert_eq!((ok.rect, ok.fallback), (placed, false));
        let bad = check(placed, 50, 100, &own, 99, 0.95, 0);
        assert_eq!((bad.rect, bad.fallback, bad.reliability), (own, true, 0.99));
    }
}
