//! "Did you mean": the known word closest to a misspelt one, for the error messages of every
//! front end (scenario keys, catalogue names, sweep paths).

/// The known word closest to `word`, when it is close enough to be a likely typo: an edit
/// distance of at most a third of its length (and at least 1), or a prefix of three or more
/// letters. A word longer than 256 bytes gets none: no key is that long, and the distance
/// costs the product of the lengths.
pub fn suggestion<'k>(word: &str, known: &[&'k str]) -> Option<&'k str> {
    if word.len() > LONGEST {
        return None;
    }
    let word = word.to_ascii_lowercase();
    let limit = (word.chars().count() / 3).max(1);
    known
        .iter()
        .map(|k| (edit_distance(&word, k), *k))
        .filter(|(d, k)| {
            *d <= limit
                || (word.len() >= 3 && (k.starts_with(word.as_str()) || word.starts_with(*k)))
        })
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

/// The longest word a suggestion is looked for, in bytes.
const LONGEST: usize = 256;

/// The optimal-string-alignment distance between two strings, by characters: insertions,
/// deletions, substitutions and swaps of neighbours each count 1 (`widht` is 1 from `width`).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let width = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * width];
    for i in 0..=a.len() {
        d[i * width] = i;
    }
    for (j, cell) in d.iter_mut().enumerate().take(width) {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[(i - 1) * width + j] + 1)
                .min(d[i * width + j - 1] + 1)
                .min(d[(i - 1) * width + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[(i - 2) * width + j - 2] + 1);
            }
            d[i * width + j] = best;
        }
    }
    d[a.len() * width + b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_catch_typos_and_prefixes() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(suggestion("widht", &["width", "weight"]), Some("width"));
        assert_eq!(
            suggestion("friction_angle", &["friction_angle_deg", "cohesion"]),
            Some("friction_angle_deg")
        );
        assert_eq!(suggestion("zzz", &["width", "weight"]), None);
    }
}
