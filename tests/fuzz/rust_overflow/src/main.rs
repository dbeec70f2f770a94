//! Hostile inputs for the generated Rust, with overflow checks and debug assertions on:
//! an arithmetic overflow or out-of-bounds index panics, and panic = "abort" ends the run
//! with SIGABRT.
//!
//!     wallfollow-overflow-fuzz random SEED COUNT INVALID   self-checking pseudo-random run
//!     wallfollow-overflow-fuzz replay < records            answers on stdout
//!     wallfollow-overflow-fuzz selftest                    overflows on purpose: proves the checks are on
//!
//! INVALID is the action code the spec declares for invalid input. The random run checks
//! the declared policy on every input: k or k1 outside 1..NUM_STATES gives INVALID; an
//! invalid k leaves (k1, fx) alone; a valid k moves k1 to k and fx by at most one, within
//! bounds, and `step` answers what `decide` answers for the state it started from.
//! Records are those of tests/fuzz/decide_fuzz.c ('d' k k1 fx[4], 's' k1 fx[4] k).

use std::io::{Read, Write};
use std::process::ExitCode;

use wallfollow::{decide, Controller, FX_MAX, FX_MIN, NUM_STATES};

/// splitmix64, as in decide_fuzz.c.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn state(&mut self) -> u8 {
        let edges = [0, 1, NUM_STATES, NUM_STATES + 1, 127, 128, 255];
        let r = self.next();
        match r % 4 {
            0 => edges[((r >> 8) % edges.len() as u64) as usize],
            1 => (r >> 16) as u8,
            _ => 1 + ((r >> 16) % u64::from(NUM_STATES)) as u8,
        }
    }

    fn fx(&mut self) -> i32 {
        let (lo, hi) = (i64::from(FX_MIN), i64::from(FX_MAX));
        let edges = [
            i64::from(i32::MIN),
            lo - 1,
            lo,
            lo + 1,
            -1,
            0,
            1,
            hi - 1,
            hi,
            hi + 1,
            i64::from(i32::MAX),
        ];
        let r = self.next();
        if r.is_multiple_of(3) {
            let e = edges[((r >> 8) % edges.len() as u64) as usize];
            return e.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32;
        }
        (r >> 32) as u32 as i32
    }
}

fn valid(k: u8) -> bool {
    (1..=NUM_STATES).contains(&k)
}

fn counter(fx: i32) -> i32 {
    fx.clamp(i32::from(FX_MIN), i32::from(FX_MAX))
}

fn controller(k1: u8, fx: i32) -> Controller {
    let mut c = Controller::new();
    c.k1 = k1;
    c.fx = counter(fx)
        .try_into()
        .expect("clamped into the counter's range");
    c
}

fn fuzz(seed: u64, count: u64, invalid: i8) -> Result<(), String> {
    let mut rng = Rng(seed);
    for _ in 0..count {
        let (k, k1, fx) = (rng.state(), rng.state(), rng.fx());
        let action = decide(k, k1, fx);
        if !(valid(k) && valid(k1)) && action != invalid {
            return Err(format!(
                "decide({k}, {k1}, {fx}) = {action}, not the invalid-input action {invalid}"
            ));
        }
        let before = controller(k1, fx);
        let mut c = before;
        let got = c.step(k);
        let expected = decide(k, before.k1, i32::from(before.fx));
        if !valid(k) {
            if got != invalid || c != before {
                return Err(format!("step({k}) from {before:?} = {got} -> {c:?}: invalid k must give {invalid} and keep the state"));
            }
        } else if got != expected || c.k1 != k || (i32::from(c.fx) - i32::from(before.fx)).abs() > 1
        {
            return Err(format!(
                "step({k}) from {before:?} = {got} -> {c:?}; decide says {expected}"
            ));
        }
    }
    Ok(())
}

fn replay() -> Result<(), String> {
    let mut input = Vec::new();
    std::io::stdin()
        .read_to_end(&mut input)
        .map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for record in input.chunks(7) {
        let [tag, a, b, c, d, e, f] =
            <[u8; 7]>::try_from(record).map_err(|_| "truncated record".to_string())?;
        match tag {
            b'd' => out.push(decide(a, b, i32::from_le_bytes([c, d, e, f])) as u8),
            b's' => {
                let mut s = controller(a, i32::from_le_bytes([b, c, d, e]));
                out.push(s.step(f) as u8);
                out.push(s.k1);
                out.extend_from_slice(&i32::from(s.fx).to_le_bytes());
            }
            other => return Err(format!("unknown record tag {other}")),
        }
    }
    std::io::stdout().write_all(&out).map_err(|e| e.to_string())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let result = match args.iter().map(String::as_str).collect::<Vec<_>>()[1..] {
        ["random", seed, count, invalid] => match (seed.parse(), count.parse(), invalid.parse()) {
            (Ok(seed), Ok(count), Ok(invalid)) => fuzz(seed, count, invalid).map(|()| println!("{count} inputs, 0 mismatches")),
            _ => Err("SEED, COUNT and INVALID must be numbers".to_string()),
        },
        ["replay"] => replay(),
        ["selftest"] => {
            let big = std::hint::black_box(i8::MAX);
            println!("{}", big + std::hint::black_box(1)); // must panic: overflow checks are on
            Ok(())
        }
        _ => Err("usage: wallfollow-overflow-fuzz random SEED COUNT INVALID | replay < records | selftest".to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{message}");
            ExitCode::FAILURE
        }
    }
}
