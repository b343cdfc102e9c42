//! Occupied grid cells merged into few axis-aligned rectangles, exactly:
//! the rectangles cover every occupied cell and no free one, and no two
//! overlap.
//!
//! The merge is greedy, row by row from the top: an occupied cell not yet
//! covered starts a run as far right as the row stays occupied and
//! uncovered, and the run grows down while every cell below it is too.
//! Walls and rooms, a map's usual shapes, become one rectangle each.

/// A rectangle of cells: columns `col..col + width`, rows `row..row + height`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellRect {
    /// The leftmost column.
    pub col: usize,
    /// The top row.
    pub row: usize,
    /// Columns covered.
    pub width: usize,
    /// Rows covered.
    pub height: usize,
}

/// Merges the occupied cells of a `width` × `height` grid (row-major,
/// row 0 at the top) into disjoint rectangles that cover exactly them.
pub fn merge_cells(occupied: &[bool], width: usize, height: usize) -> Vec<CellRect> {
    let mut covered = vec![false; occupied.len()];
    let open = |covered: &[bool], c: usize, r: usize| {
        let i = r * width + c;
        occupied[i] && !covered[i]
    };
    let mut rects = Vec::new();
    for row in 0..height {
        let mut col = 0;
        while col < width {
            if !open(&covered, col, row) {
                col += 1;
                continue;
            }
            let mut w = 1;
            while col + w < width && open(&covered, col + w, row) {
                w += 1;
            }
            let mut h = 1;
            while row + h < height && (col..col + w).all(|c| open(&covered, c, row + h)) {
                h += 1;
            }
            for r in row..row + h {
                covered[r * width + col..r * width + col + w].fill(true);
            }
            rects.push(CellRect {
                col,
                row,
                width: w,
                height: h,
            });
            col += w;
        }
    }
    rects
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The cells the rectangles cover, and whether any is covered twice.
    fn paint(rects: &[CellRect], width: usize, height: usize) -> (Vec<bool>, bool) {
        let mut cells = vec![0u8; width * height];
        for r in rects {
            for row in r.row..r.row + r.height {
                for col in r.col..r.col + r.width {
                    cells[row * width + col] += 1;
                }
            }
        }
        let twice = cells.iter().any(|&c| c > 1);
        (cells.into_iter().map(|c| c > 0).collect(), twice)
    }

    proptest! {
        /// Any grid: the rectangles paint back exactly the occupied cells,
        /// each once.
        #[test]
        fn merging_is_exact(width in 1usize..24, height in 1usize..24,
                            bits in prop::collection::vec(any::<bool>(), 576)) {
            let occupied = &bits[..width * height];
            let rects = merge_cells(occupied, width, height);
            let (painted, twice) = paint(&rects, width, height);
            prop_assert_eq!(painted.as_slice(), occupied);
            prop_assert!(!twice);
        }
    }

    #[test]
    fn a_wall_and_a_room_are_few_rectangles() {
        // A 10 × 6 grid: a solid border and one pillar of 2 × 2.
        let (w, h) = (10, 6);
        let occupied: Vec<bool> = (0..w * h)
            .map(|i| {
                let (c, r) = (i % w, i / w);
                c == 0
                    || r == 0
                    || c == w - 1
                    || r == h - 1
                    || ((4..6).contains(&c) && (2..4).contains(&r))
            })
            .collect();
        let rects = merge_cells(&occupied, w, h);
        assert_eq!(rects.len(), 5, "{rects:?}");
        assert_eq!(merge_cells(&[false; 12], 4, 3), Vec::new());
    }
}
