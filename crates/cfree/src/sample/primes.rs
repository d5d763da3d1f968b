//! The first n primes, by trial division against the primes found so far (O(n √p_n); the
//! 1000th prime is 7919, so this is instant for every dimension cfree supports).

/// The first `n` primes: 2, 3, 5, 7, 11, …
pub fn first_primes(n: usize) -> Vec<u64> {
    let mut out: Vec<u64> = Vec::with_capacity(n);
    let mut c = 2u64;
    while out.len() < n {
        if out.iter().take_while(|&&p| p * p <= c).all(|&p| !c.is_multiple_of(p)) {
            out.push(c);
        }
        c += 1;
    }
    out
}
