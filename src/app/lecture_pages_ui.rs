//! A step text too long for the presentation overlay even at its least size continues on
//! another page: PageDown shows the rest before the next step, PageUp goes back a page
//! (from a step's first page to the previous step's last). Never cut with "…".

use super::ShadelabApp;

/// The pages of a laid-out text: `rows` are its rows' (top, bottom), in order; each page is a
/// run of whole rows at most `max` high (a taller row alone), as (top, bottom).
pub fn pages(rows: &[(f32, f32)], max: f32) -> Vec<(f32, f32)> {
    let Some(&(first, _)) = rows.first() else { return vec![(0.0, 0.0)] };
    let (mut pages, mut start, mut end) = (Vec::new(), first, first);
    for &(top, bottom) in rows {
        if bottom - start > max && end > start {
            pages.push((start, end));
            start = top;
        }
        end = bottom;
    }
    pages.push((start, end));
    pages
}

impl ShadelabApp {
    /// The overlay's pages in presentation mode (1 elsewhere: the panel shows the whole text).
    fn overlay_pages(&self) -> (usize, usize) {
        let shown = self.lecture.as_ref().and_then(|l| l.overlay.filter(|_| self.presentation.on && !l.blank));
        shown.map_or((0, 1), |o| (o.page, o.pages))
    }

    /// PageDown: the overlay's next page, else the next step.
    pub fn next_page_or_step(&mut self) {
        let (page, pages) = self.overlay_pages();
        match &mut self.lecture {
            Some(l) if page + 1 < pages => l.page = page + 1,
            _ => self.step_by(1),
        }
    }

    /// PageUp: the overlay's page before, else the previous step at its last page.
    pub fn previous_page_or_step(&mut self) {
        let (page, _) = self.overlay_pages();
        let Some(l) = &mut self.lecture else { return };
        if page > 0 {
            l.page = page - 1;
        } else if l.step > 0 {
            self.step_by(-1);
            if let Some(l) = &mut self.lecture {
                // Clamped to the last page when the overlay lays it out.
                l.page = usize::MAX;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pages_break_between_whole_rows() {
        let rows: Vec<(f32, f32)> = (0..10).map(|k| (k as f32 * 10.0, k as f32 * 10.0 + 10.0)).collect();
        assert_eq!(pages(&rows, 100.0), vec![(0.0, 100.0)]);
        assert_eq!(pages(&rows, 45.0), vec![(0.0, 40.0), (40.0, 80.0), (80.0, 100.0)]);
        // A row taller than a page is a page of its own.
        assert_eq!(
            pages(&[(0.0, 10.0), (10.0, 80.0), (80.0, 90.0)], 30.0),
            vec![(0.0, 10.0), (10.0, 80.0), (80.0, 90.0)]
        );
        assert_eq!(pages(&[], 30.0).len(), 1);
    }
}
