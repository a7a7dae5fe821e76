//! The message board `M(t)` and its supplier list `L(t)` (SPEC §1).

use crate::message::{Message, MessageList};

/// Who posted a board message: the entry of the supplier list `L(t)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Supplier {
    /// The input interface (the seed's reserved symbol). Bucket-brigade
    /// payments to it leave the system (go to the environment).
    Sensor,
    /// The classifier with this population index posted it at the previous cycle.
    Classifier(usize),
    /// The classifier that posted it has since been replaced by rule
    /// discovery; payments to it leave the system.
    Retired,
}

/// A message board with its supplier list. Messages are kept in posting
/// order; `clear` keeps all storage so a steady-state cycle never allocates.
#[derive(Debug, Clone, Default)]
pub struct Board {
    messages: MessageList,
    suppliers: Vec<Supplier>,
}

impl Board {
    /// An empty board.
    pub fn new() -> Board {
        Board::default()
    }

    /// The messages, in posting order.
    pub fn messages(&self) -> &[Message] {
        self.messages.as_slice()
    }

    /// The supplier of each message (parallel to [`messages`](Self::messages)).
    pub fn suppliers(&self) -> &[Supplier] {
        &self.suppliers
    }

    /// Number of messages.
    pub fn len(&self) -> usize {
        self.messages.len()
    }

    /// True when no message is posted.
    pub fn is_empty(&self) -> bool {
        self.messages.len() == 0
    }

    /// Removes every message (keeps storage).
    pub fn clear(&mut self) {
        self.messages.clear();
        self.suppliers.clear();
    }

    /// Posts a copy of `m`, supplied by `supplier`.
    pub fn post(&mut self, m: &Message, supplier: Supplier) {
        self.messages.push_copy(m);
        self.suppliers.push(supplier);
    }

    /// Index of the first message matched by `pred`, in posting order.
    pub fn find(&self, pred: impl FnMut(&Message) -> bool) -> Option<usize> {
        self.messages().iter().position(pred)
    }

    /// Marks every message supplied by classifier `index` as [`Supplier::Retired`].
    pub fn retire(&mut self, index: usize) {
        for s in &mut self.suppliers {
            if *s == Supplier::Classifier(index) {
                *s = Supplier::Retired;
            }
        }
    }
}
