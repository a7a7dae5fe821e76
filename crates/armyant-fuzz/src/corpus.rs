//! Valid inputs to start from, one set per target.

use crate::target::{Ctx, Target, fuzz_key};
use armyant_core::{AgentId, SeedStreams};
use armyant_dlcs::NetMessage;
use armyant_lcs::RuleBase;
use armyant_transport::{Encoder, swarm_id};
use std::path::Path;

/// A rule file of three rules on 6-bit messages.
const RULES: &str = "# armyant rules v1\n# l=6 k=1 n=3\n\
                     010011 : 11##11  S=3 age=0 exp=0 fired=0\n\
                     011### : 11##01  S=9.5 age=4 exp=2 fired=1\n\
                     ##1#0# : 000000  S=0.25 age=10 exp=7 fired=3\n";

/// A two-rule DCS rule set on a 2-D input and a 1-D action.
const DCS: &str = r#"{"width":0.3,"inputs":["left","right"],"actions":["turn"],
"rules":[{"centre":[0.1,0.9],"value":0.5,"action":[0.2],"sigma":[0.1],"certainty":[10.0]},
{"centre":[0.7,0.2],"value":-0.25,"action":[-0.4],"sigma":[0.5],"certainty":[2.0]}],
"links":[[1],[0]]}"#;

/// `target`'s valid inputs: the shipped scenarios (`repo/scenarios`), a few
/// overrides on them, a rule file, a DCS rule set, a grown XCS population,
/// and DLCS frames of every message type.
pub fn corpus(target: Target, repo: &Path) -> Vec<Vec<u8>> {
    match target {
        Target::Scenario => shipped(repo)
            .into_iter()
            .map(|(_, t)| t.into_bytes())
            .collect(),
        Target::Override => {
            let sets = [
                "scenario.seeds=3",
                "scenario.trials=2\nenvironment.max_steps=50",
                "controllers.lcs.discovery.mutation=0.2",
                "dlcs.agents=3\ndlcs.max_steps=100",
                "dcs.units_max=50",
                "heartbeat.coupling=0.3",
                "xcs.alpha=0.5",
                "docking.scene=\"arena\"\ndocking.arena_radius=12",
            ];
            let names: Vec<String> = shipped(repo).into_iter().map(|(n, _)| n).collect();
            names
                .iter()
                .flat_map(|n| sets.iter().map(move |s| format!("{n}\n{s}\n").into_bytes()))
                .collect()
        }
        Target::RuleFile => vec![
            RULES.as_bytes().to_vec(),
            b"# armyant rules v1\n# l=4 k=2 n=1\n01## 1### : 0#0#  S=1\n".to_vec(),
        ],
        Target::DcsJson => vec![DCS.as_bytes().to_vec()],
        Target::XcsJson => vec![grown_population(repo).into_bytes()],
        Target::Wire => frames(),
        Target::SignedBody => bodies(),
    }
}

/// The corpus rule file's rules (the signed-body target's agent runs them).
pub(crate) fn rules() -> Vec<armyant_lcs::Classifier> {
    RuleBase::parse(RULES)
        .expect("the corpus rule file parses")
        .rules
}

/// The DLCS messages of [`frames`]: one classifier, one action, one payoff.
fn messages() -> Vec<NetMessage> {
    let rules = rules();
    vec![
        NetMessage::classifier(&rules[1]),
        NetMessage::Action {
            message: "0101".parse().expect("a message"),
            bid: 2.5,
            rule: 3,
            revision: 1,
        },
        NetMessage::Action {
            message: "010011".parse().expect("a message"),
            bid: 20.0,
            rule: 1,
            revision: 0,
        },
        NetMessage::Payoff {
            rule: 2,
            revision: 0,
            amount: 0.75,
        },
    ]
}

/// Frame bodies as agents send them: batches (`Vec<NetMessage>`) of one
/// message of each type, of all of them, and empty.
fn bodies() -> Vec<Vec<u8>> {
    let msgs = messages();
    let mut batches: Vec<Vec<NetMessage>> = msgs.iter().map(|m| vec![m.clone()]).collect();
    batches.push(msgs);
    batches.push(Vec::new());
    batches
        .iter()
        .map(|b| postcard::to_allocvec(b).expect("a batch encodes"))
        .collect()
}

/// `(name, text)` of every shipped scenario, in name order.
fn shipped(repo: &Path) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(repo.join("scenarios"))
        .map(|d| {
            d.filter_map(Result::ok)
                .filter_map(|e| {
                    let p = e.path();
                    let name = p.file_stem()?.to_str()?.to_string();
                    (p.extension()? == "toml")
                        .then(|| std::fs::read_to_string(&p).ok().map(|t| (name, t)))
                        .flatten()
                })
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}

/// An XCS population grown by covering and learning on random 6-bit inputs.
fn grown_population(repo: &Path) -> String {
    let ctx = Ctx::new(repo);
    let mut xcs = ctx.xcs();
    let streams = SeedStreams::new(1);
    let (mut env, mut rng) = (streams.stream("env"), streams.stream("xcs"));
    for _ in 0..300 {
        let input: Vec<bool> = (0..6)
            .map(|_| rand::Rng::random_bool(&mut env, 0.5))
            .collect();
        let address = usize::from(input[0]) * 2 + usize::from(input[1]);
        let answer = usize::from(input[2 + address]);
        let a = xcs.act(&input, true, &mut rng).expect("6 bits");
        xcs.reward(if a == answer { 1000.0 } else { 0.0 })
            .expect("after act");
        xcs.end_episode(&mut rng).expect("after reward");
    }
    xcs.to_json()
}

/// Frames of every DLCS message type, broadcast and direct.
fn frames() -> Vec<Vec<u8>> {
    let mut enc = Encoder::new(&fuzz_key(), swarm_id("fuzz"), AgentId(0), 1);
    let mut out = Vec::new();
    for m in messages()
        .iter()
        .filter(|m| !matches!(m, NetMessage::Action { rule: 1, .. }))
    {
        out.push(enc.encode(None, m).expect("encodes"));
        out.push(enc.encode(Some(AgentId(1)), m).expect("encodes"));
    }
    out
}
