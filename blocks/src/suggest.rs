//! Did-you-mean: the one rule every error message of ferrolink uses to suggest a name,
//! in a formula (`expr`), in a block's parameters, and in the diagram around them, so
//! suggestions behave alike everywhere.

/// The closest of `candidates` to `name`, if close enough to be a likely typo: at most
/// one edit (Damerau-Levenshtein) per three characters, or one a prefix of the other.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (strsim::damerau_levenshtein(name, c), c))
        .filter(|(d, c)| {
            *d <= limit || (c.len() > 2 && (c.starts_with(name) || name.starts_with(*c)))
        })
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}
