//! Which steps go into the handout (`--steps 1-5,9`) and on what paper.

use super::HandoutError;

/// The paper the handout is laid out on (portrait).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Paper {
    #[default]
    A4,
    Letter,
}

impl Paper {
    pub const ALL: [Paper; 2] = [Paper::A4, Paper::Letter];

    /// The command line's name for it.
    pub fn name(self) -> &'static str {
        match self {
            Paper::A4 => "a4",
            Paper::Letter => "letter",
        }
    }

    /// Width and height in points (1/72 inch): A4 is 210 × 297 mm, US Letter 8.5 × 11 in.
    pub fn size_pt(self) -> [f32; 2] {
        match self {
            Paper::A4 => [595.28, 841.89],
            Paper::Letter => [612.0, 792.0],
        }
    }

    /// By name, in any case ("A4", "letter").
    pub fn from_name(name: &str) -> Result<Paper, HandoutError> {
        Paper::ALL
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(name))
            .ok_or_else(|| HandoutError::Paper { name: name.to_owned() })
    }
}

/// The step numbers (from 1) that `spec` names, in its order, each once: numbers and
/// ascending ranges separated by commas ("1-5,9"). `count` is the lecture's step count.
pub fn parse_steps(spec: &str, count: usize) -> Result<Vec<usize>, HandoutError> {
    let error = |reason: String| HandoutError::Steps { spec: spec.to_owned(), reason, count };
    let number = |s: &str| -> Result<usize, HandoutError> {
        let s = s.trim();
        let n: usize = s.parse().map_err(|_| error(format!("{s:?} is not a step number")))?;
        match n {
            0 => Err(error("steps are numbered from 1".into())),
            n if n > count => Err(error(format!("step {n} is past the last step"))),
            n => Ok(n),
        }
    };
    let mut steps = Vec::new();
    for part in spec.split(',') {
        let (from, to) = match part.split_once('-') {
            Some((a, b)) => (number(a)?, number(b)?),
            None => {
                let n = number(part)?;
                (n, n)
            }
        };
        if from > to {
            return Err(error(format!("the range {from}-{to} goes down (write {to}-{from})")));
        }
        for n in from..=to {
            if !steps.contains(&n) {
                steps.push(n);
            }
        }
    }
    Ok(steps)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used)]
    use super::*;

    #[test]
    fn numbers_and_ranges() {
        assert_eq!(parse_steps("1-5,9", 21).unwrap(), [1, 2, 3, 4, 5, 9]);
        assert_eq!(parse_steps("3", 21).unwrap(), [3]);
        assert_eq!(parse_steps(" 7 , 2-3,3", 21).unwrap(), [7, 2, 3]);
        assert_eq!(parse_steps("21-21", 21).unwrap(), [21]);
    }

    #[test]
    fn bad_specs_say_what_is_allowed() {
        let msg = |s: &str| parse_steps(s, 21).unwrap_err().to_string();
        assert_eq!(
            msg("0"),
            "--steps 0: steps are numbered from 1; write step numbers and ranges such as 1-5,9 (this lecture has steps 1 to 21)"
        );
        assert!(msg("5-3").contains("the range 5-3 goes down (write 3-5)"), "{}", msg("5-3"));
        assert!(msg("30").contains("step 30 is past the last step"), "{}", msg("30"));
        assert!(msg("1-30").contains("step 30 is past the last step"));
        assert!(msg("abc").contains("\"abc\" is not a step number"), "{}", msg("abc"));
        assert!(msg("").contains("\"\" is not a step number"));
        assert!(msg("1,,2").contains("is not a step number"));
        assert!(msg("1-2-3").contains("\"2-3\" is not a step number"));
        assert!(!msg("abc").contains('\n'));
    }

    #[test]
    fn paper_by_name() {
        assert_eq!(Paper::from_name("A4").unwrap(), Paper::A4);
        assert_eq!(Paper::from_name("letter").unwrap(), Paper::Letter);
        assert_eq!(
            Paper::from_name("a5").unwrap_err().to_string(),
            "--paper a5: not a paper size; allowed: a4, letter"
        );
    }
}
