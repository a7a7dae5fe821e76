//! The shared transport suite over Zenoh peers on 127.0.0.1.
#![cfg(feature = "zenoh")]

use armyant_core::AgentId;
use armyant_transport::conformance::{self, Swarm};
use armyant_transport::zenoh::{ZenohOptions, ZenohTransport, free_local_port};
use std::time::Duration;

struct Net {
    swarms: u32,
}

impl Swarm for Net {
    type Endpoint = ZenohTransport;
    fn endpoints(&mut self, n: usize) -> Vec<ZenohTransport> {
        // A fresh swarm name per call, so frames of an earlier check (whose
        // sessions may still be closing) cannot arrive.
        self.swarms += 1;
        let swarm = format!("conf-{}-{}", std::process::id(), self.swarms);
        let seed = format!("tcp/127.0.0.1:{}", free_local_port().unwrap());
        let mut eps = Vec::new();
        for i in 0..n {
            let (listen, connect) = if i == 0 {
                (vec![seed.clone()], vec![])
            } else {
                (vec!["tcp/127.0.0.1:0".to_string()], vec![seed.clone()])
            };
            let o = ZenohOptions::peer(&swarm, &listen, &connect);
            eps.push(ZenohTransport::open(AgentId(i as u32), &o).unwrap());
        }
        for e in &eps {
            assert!(e.wait_for_peers(n - 1, Duration::from_secs(10)));
        }
        // Let the subscriptions' declarations reach every peer.
        std::thread::sleep(Duration::from_millis(300));
        eps
    }
    fn settle(&mut self) {
        std::thread::sleep(Duration::from_millis(10));
    }
    fn max_rounds(&self) -> usize {
        300
    }
}

#[test]
fn zenoh_passes_the_transport_suite() {
    conformance::run_all(&mut Net { swarms: 0 }).unwrap();
}
