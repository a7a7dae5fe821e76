//! Property tests: the bit-parallel words equal their naive definitions.

use armyant_lcs::{Classifier, Message, RuleBase, Symbol, Ternary};
use proptest::prelude::*;

fn symbol() -> impl Strategy<Value = Symbol> {
    prop_oneof![Just(Symbol::Zero), Just(Symbol::One), Just(Symbol::Hash)]
}

/// A word and a message of the same random length (crossing word boundaries).
fn word_and_message() -> impl Strategy<Value = (Vec<Symbol>, Vec<bool>)> {
    (1usize..=300).prop_flat_map(|len| {
        (
            prop::collection::vec(symbol(), len),
            prop::collection::vec(any::<bool>(), len),
        )
    })
}

fn ternary(symbols: &[Symbol]) -> Ternary {
    let mut t = Ternary::all_hash(symbols.len());
    for (i, &s) in symbols.iter().enumerate() {
        t.set(i, s);
    }
    t
}

fn naive_match(symbols: &[Symbol], bits: &[bool]) -> bool {
    symbols.len() == bits.len()
        && symbols.iter().zip(bits).all(|(s, &b)| match s {
            Symbol::Hash => true,
            Symbol::Zero => !b,
            Symbol::One => b,
        })
}

/// A message the word matches: its specific bits forced onto random bits,
/// so matching messages are as common as non-matching ones.
fn matching_bits(symbols: &[Symbol], bits: &[bool]) -> Vec<bool> {
    symbols
        .iter()
        .zip(bits)
        .map(|(s, &b)| match s {
            Symbol::Hash => b,
            Symbol::Zero => false,
            Symbol::One => true,
        })
        .collect()
}

proptest! {
    #[test]
    fn a_ternary_match_equals_the_per_symbol_definition((symbols, bits) in word_and_message(), flip in any::<prop::sample::Index>()) {
        let t = ternary(&symbols);
        prop_assert_eq!(t.matches(&Message::from_bits(&bits)), naive_match(&symbols, &bits));
        let mut hit = matching_bits(&symbols, &bits);
        prop_assert!(t.matches(&Message::from_bits(&hit)));
        let i = flip.index(hit.len());
        hit[i] = !hit[i];
        prop_assert_eq!(t.matches(&Message::from_bits(&hit)), symbols[i] == Symbol::Hash);
    }

    #[test]
    fn resolve_equals_the_per_symbol_definition((symbols, bits) in word_and_message()) {
        let expected: Vec<bool> = symbols.iter().zip(&bits).map(|(s, &b)| match s {
            Symbol::Hash => b,
            Symbol::Zero => false,
            Symbol::One => true,
        }).collect();
        prop_assert_eq!(ternary(&symbols).resolve(&Message::from_bits(&bits)), Message::from_bits(&expected));
    }

    #[test]
    fn specificity_is_the_fraction_of_specific_symbols((symbols, _bits) in word_and_message()) {
        let specific = symbols.iter().filter(|&&s| s != Symbol::Hash).count();
        prop_assert_eq!(ternary(&symbols).specificity(), specific as f64 / symbols.len() as f64);
    }

    #[test]
    fn ternary_text_round_trips((symbols, _bits) in word_and_message()) {
        let t = ternary(&symbols);
        let text = t.to_string();
        prop_assert_eq!(text.chars().count(), symbols.len());
        prop_assert_eq!(text.parse::<Ternary>().unwrap(), t);
    }

    #[test]
    fn message_text_round_trips(bits in prop::collection::vec(any::<bool>(), 0..300)) {
        let m = Message::from_bits(&bits);
        let back: Message = m.to_string().parse().unwrap();
        prop_assert_eq!(back.bits().collect::<Vec<_>>(), bits);
        prop_assert_eq!(back, m);
    }

    #[test]
    fn a_rule_file_round_trips_exactly(rb in rule_base()) {
        let text = rb.to_text();
        prop_assert_eq!(RuleBase::parse(&text), Ok(rb));
    }
}

fn finite_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
        -1e3f64..1e3,
        Just(0.0),
        Just(f64::MIN_POSITIVE),
        Just(f64::MAX),
    ]
}

fn rule_base() -> impl Strategy<Value = RuleBase> {
    (1usize..=70, 1usize..=3, 0usize..=6).prop_flat_map(|(l, k, n)| {
        let word = move || prop::collection::vec(symbol(), l).prop_map(|s| ternary(&s));
        let rule = (
            prop::collection::vec(word(), k),
            word(),
            finite_f64(),
            any::<u64>(),
            any::<u64>(),
            any::<u64>(),
        )
            .prop_map(|(conditions, action, strength, age, experience, fired)| {
                Classifier {
                    conditions,
                    action,
                    strength,
                    age,
                    experience,
                    fired,
                }
            });
        prop::collection::vec(rule, n).prop_map(move |rules| RuleBase {
            message_len: l,
            conditions_per_rule: k,
            rules,
        })
    })
}
