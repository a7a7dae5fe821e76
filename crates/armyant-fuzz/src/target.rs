//! What is fuzzed: each target takes bytes as the program takes them.

use armyant_core::AgentId;
use armyant_dcs::RuleSet;
use armyant_dlcs::NetMessage;
use armyant_lcs::RuleBase;
use armyant_scenario::{Override, load_str};
use armyant_transport::{Decoder, SwarmKey, swarm_id};
use armyant_xcs::{Xcs, XcsParams};
use std::path::{Path, PathBuf};

/// A parser or decoder under test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Target {
    /// A scenario file (`armyant validate FILE`).
    Scenario,
    /// `--set` overrides on a shipped scenario: the input's first line
    /// names the scenario, each further line is one `key.path=value`.
    Override,
    /// A rule file (`armyant rules show`); what parses must print and parse
    /// back to the same rules.
    RuleFile,
    /// A DCS rule set (`armyant dcs rules`): JSON, checked, printed and
    /// evaluated at the origin.
    DcsJson,
    /// An XCS population (`Xcs::load_json`); what loads must save and load
    /// back to the same population.
    XcsJson,
    /// A DLCS frame off the network, decoded by an agent of the swarm.
    Wire,
    /// A DLCS frame *body* (the postcard `Vec<NetMessage>` batch an agent
    /// sends), mutated and then framed and signed with the swarm's key, so
    /// that it passes authentication and reaches the body decoder (a
    /// mutated whole frame almost never does: its MAC fails). A body that
    /// decodes must encode back stably and is then received and stepped by
    /// a DLCS agent.
    SignedBody,
}

/// How a target answered an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// The input was valid.
    Accepted,
    /// The input was refused with an error.
    Rejected,
}

impl Target {
    /// Every target.
    pub const ALL: [Target; 7] = [
        Target::Scenario,
        Target::Override,
        Target::RuleFile,
        Target::DcsJson,
        Target::XcsJson,
        Target::Wire,
        Target::SignedBody,
    ];

    /// The target's name (`scenario`, `override`, …).
    pub fn name(self) -> &'static str {
        match self {
            Target::Scenario => "scenario",
            Target::Override => "override",
            Target::RuleFile => "rule-file",
            Target::DcsJson => "dcs-json",
            Target::XcsJson => "xcs-json",
            Target::Wire => "wire",
            Target::SignedBody => "signed-body",
        }
    }

    /// Tokens worth splicing into this target's inputs.
    pub(crate) fn tokens(self) -> &'static [&'static [u8]] {
        const NUMBERS: &[&[u8]] = &[
            b"0",
            b"-1",
            b"1e308",
            b"-1e308",
            b"5e-324",
            b"nan",
            b"inf",
            b"-inf",
            b"4294967296",
            b"18446744073709551615",
            b"9223372036854775807",
            b"1000000000",
            b"0.5",
            b"-0.0",
        ];
        match self {
            Target::Scenario | Target::Override => &[
                b"0",
                b"-1",
                b"1e308",
                b"5e-324",
                b"nan",
                b"inf",
                b"4294967296",
                b"9223372036854775807",
                b"1000000000",
                b"\"",
                b"[",
                b"]",
                b"{",
                b"}",
                b"=",
                b".",
                b"\n[",
                b"true",
                b"\"\"",
                b"[[",
                b"#",
            ],
            Target::RuleFile => &[
                b"#",
                b":",
                b"1",
                b"0",
                b"k=1000000000",
                b"l=4097",
                b"n=",
                b"S=",
                b"age=",
                b"\n",
                b" ",
                b"18446744073709551615",
                b"nan",
                b"-1",
            ],
            Target::DcsJson | Target::XcsJson => &[
                b"[",
                b"]",
                b"{",
                b"}",
                b",",
                b":",
                b"\"",
                b"null",
                b"1e308",
                b"-1",
                b"nan",
                b"[]",
                b"{}",
                b"18446744073709551615",
                b"0",
            ],
            Target::Wire | Target::SignedBody => NUMBERS,
        }
    }

    /// Feeds one input. Panics on a defect (the harness catches it).
    pub(crate) fn feed(self, input: &[u8], ctx: &Ctx) -> Outcome {
        let ok = |b: bool| {
            if b {
                Outcome::Accepted
            } else {
                Outcome::Rejected
            }
        };
        match self {
            Target::Scenario => {
                let Ok(text) = std::str::from_utf8(input) else {
                    return Outcome::Rejected;
                };
                ok(load_str(text, "fuzz.toml", &ctx.scenarios, &[]).is_ok())
            }
            Target::Override => {
                let Ok(text) = std::str::from_utf8(input) else {
                    return Outcome::Rejected;
                };
                let mut lines = text.lines();
                let name = lines.next().unwrap_or("").trim();
                let Some(base) = ctx.base(name) else {
                    return Outcome::Rejected;
                };
                let Ok(overrides) = lines.map(Override::parse).collect::<Result<Vec<_>, _>>()
                else {
                    return Outcome::Rejected;
                };
                ok(load_str(&base, "base.toml", &ctx.scenarios, &overrides).is_ok())
            }
            Target::RuleFile => {
                let Ok(text) = std::str::from_utf8(input) else {
                    return Outcome::Rejected;
                };
                let Ok(rules) = RuleBase::parse(text) else {
                    return Outcome::Rejected;
                };
                let again = RuleBase::parse(&rules.to_text())
                    .unwrap_or_else(|e| panic!("a parsed rule file does not parse back: {e}"));
                assert_eq!(again.to_text(), rules.to_text(), "rule file round trip");
                Outcome::Accepted
            }
            Target::DcsJson => {
                let Ok(set) = serde_json::from_slice::<RuleSet>(input) else {
                    return Outcome::Rejected;
                };
                if set.check().is_err() {
                    return Outcome::Rejected;
                }
                let _ = set.to_text();
                let dim = set.rules.first().map_or(0, |r| r.centre.len());
                let _ = set.evaluate(&vec![0.0; dim]);
                Outcome::Accepted
            }
            Target::XcsJson => {
                let Ok(json) = std::str::from_utf8(input) else {
                    return Outcome::Rejected;
                };
                let mut xcs = ctx.xcs();
                if xcs.load_json(json).is_err() {
                    return Outcome::Rejected;
                }
                let saved = xcs.to_json();
                let mut back = ctx.xcs();
                back.load_json(&saved)
                    .unwrap_or_else(|e| panic!("a saved population does not load: {e}"));
                assert_eq!(back.to_json(), saved, "population round trip");
                Outcome::Accepted
            }
            Target::Wire => {
                let mut d = Decoder::new(&ctx.key, swarm_id("fuzz"), AgentId(1));
                ok(d.decode::<NetMessage>(input).is_ok())
            }
            Target::SignedBody => signed_body(input, ctx),
        }
    }
}

/// Bytes serialised as themselves (postcard writes a `u8` tuple element
/// as one byte, with no length prefix): the body of a frame the real
/// [`Encoder`] frames and signs.
struct Raw<'a>(&'a [u8]);

impl serde::Serialize for Raw<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple as _;
        let mut t = s.serialize_tuple(self.0.len())?;
        for b in self.0 {
            t.serialize_element(b)?;
        }
        t.end()
    }
}

/// [`Target::SignedBody`].
fn signed_body(body: &[u8], ctx: &Ctx) -> Outcome {
    use armyant_transport::{DropReason, Encoder, FaultModel, LocalBus, SecureChannel, Transport};
    let mut enc = Encoder::new(&ctx.key, swarm_id("fuzz"), AgentId(0), 1);
    let frame = enc
        .encode(None, &Raw(body))
        .expect("raw bytes always serialise");
    let mut d = Decoder::new(&ctx.key, swarm_id("fuzz"), AgentId(1));
    let batch = match d.decode::<Vec<NetMessage>>(&frame) {
        Ok(delivery) => delivery.body,
        // Signed with the swarm's key: only the body (or its size) can be wrong.
        Err(DropReason::Malformed | DropReason::Oversized) => return Outcome::Rejected,
        Err(other) => panic!("a signed frame was dropped as {}", other.name()),
    };
    // What decodes encodes back, and that encoding is stable.
    let again = postcard::to_allocvec(&batch).expect("a decoded batch encodes");
    let back: Vec<NetMessage> = postcard::from_bytes(&again).expect("an encoded batch decodes");
    assert_eq!(
        postcard::to_allocvec(&back).expect("encodes"),
        again,
        "body round trip"
    );
    // An agent of the swarm receives the frame and runs a whole cycle on it.
    let streams = armyant_core::SeedStreams::new(1);
    let bus = LocalBus::new(FaultModel::perfect(), streams.stream("bus"));
    let mut sender = bus.endpoint(AgentId(0));
    let ch = SecureChannel::new(bus.endpoint(AgentId(1)), &ctx.key, swarm_id("fuzz"), 0);
    let params = armyant_dlcs::DlcsParams {
        action_passing: true,
        classifier_passing: true,
        payoff_passing: true,
        ..armyant_dlcs::DlcsParams::default()
    };
    let mut agent = armyant_dlcs::DlcsAgent::new(
        ctx.lcs.clone(),
        ctx.rules.clone(),
        &armyant_lcs::CreditParams::BucketBrigade {
            head_tax: 0.01,
            bid_tax: 0.01,
        },
        &armyant_lcs::DiscoveryParams::None,
        params,
        ch,
    )
    .expect("the fuzz agent's parameters are valid");
    sender.broadcast(&frame).expect("the bus takes a frame");
    bus.advance();
    let mut rng = streams.stream("agent");
    let sensors = ["010011".parse().expect("a message")];
    agent.step(&sensors, &mut rng);
    agent.reinforce(1.0, &mut rng);
    assert_eq!(
        agent.drops().total(),
        0,
        "the agent dropped a frame the decoder took"
    );
    Outcome::Accepted
}

/// What the targets need besides the input.
pub(crate) struct Ctx {
    pub(crate) repo: PathBuf,
    scenarios: PathBuf,
    pub(crate) key: SwarmKey,
    /// The [`Target::SignedBody`] agent's classifier system: 6-bit
    /// messages, one condition a rule (the corpus rule file's shape).
    lcs: armyant_lcs::LcsParams,
    /// Its rules (the corpus rule file's).
    rules: Vec<armyant_lcs::Classifier>,
}

impl Ctx {
    pub(crate) fn new(repo: &Path) -> Ctx {
        Ctx {
            repo: repo.to_path_buf(),
            scenarios: repo.join("scenarios"),
            key: fuzz_key(),
            lcs: armyant_lcs::LcsParams {
                message_len: 6,
                conditions_per_rule: 1,
                board_capacity: 2,
                tags: armyant_lcs::TagLayout::none(),
                ..armyant_lcs::LcsParams::default()
            },
            rules: crate::corpus::rules(),
        }
    }

    /// The text of shipped scenario `name` (a file name without `.toml`,
    /// no path separators).
    fn base(&self, name: &str) -> Option<String> {
        if name.is_empty() || !name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-') {
            return None;
        }
        std::fs::read_to_string(self.scenarios.join(format!("{name}.toml"))).ok()
    }

    /// The XCS whose populations [`Target::XcsJson`] loads: the 6-bit
    /// multiplexer's shape.
    pub(crate) fn xcs(&self) -> Xcs {
        Xcs::new(XcsParams::default(), 6, 2).expect("the default parameters are valid")
    }
}

/// The swarm key of the fuzzed frames (a test key: the frames never leave
/// the process).
pub(crate) fn fuzz_key() -> SwarmKey {
    SwarmKey::from_passphrase("armyant-fuzz")
}
