//! Joint names, stored as one string with offsets, and looked up through a hash table of
//! indices: a million joints cost a few allocations, not a million.

use std::hash::BuildHasher;

/// A hash table of `u32` symbols (open addressing, linear probing, at most half full), whose
/// keys the caller knows: it hashes with [`hash`] and says which symbol is which name.
///
/// Each slot holds a symbol and 32 bits of its hash, whose top bits are also its home slot,
/// so that a probe rarely reads a name that is not the one sought and the table grows
/// without rehashing names. It is hand-made for one reason: [`SymbolTable::slot_order`], which
/// lets a caller with many keys insert or look them up in the order of their slots, so that a
/// big figure's lookups make one pass over the table instead of a cache miss each.
#[derive(Clone, Default)]
pub(crate) struct SymbolTable {
    /// `0` for an empty slot, else `tag << 32 | (symbol + 1)`.
    slots: Vec<u64>,
    len: usize,
    /// `32 - log2(slots.len())`: a tag's home slot is `tag >> shift`.
    shift: u32,
}

/// The size of table (in slots, 8 bytes each: 1 MiB) from which [`SymbolTable::slot_order`]
/// sorts.
const SORTED_FROM: usize = 1 << 17;

/// The result of [`SymbolTable::find_or_insert`].
pub(crate) enum Found {
    Old(u32),
    New,
}

impl SymbolTable {
    pub(crate) fn with_capacity(symbols: usize) -> SymbolTable {
        let mut table = SymbolTable::default();
        table.reserve(symbols);
        table
    }

    /// The 32 bits of a name's [`hash`] a slot keeps (mixed once more: Fx hashes of short
    /// keys vary little in some bits).
    #[inline]
    fn tag(hash: u64) -> u32 {
        (hash.wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 32) as u32
    }

    #[inline]
    fn home(&self, tag: u32) -> usize {
        (tag >> self.shift) as usize
    }

    /// Room for `additional` more symbols without growing.
    pub(crate) fn reserve(&mut self, additional: usize) {
        let needed = (self.len + additional).saturating_mul(2).max(16);
        if needed <= self.slots.len() {
            return;
        }
        let bits = needed.next_power_of_two().trailing_zeros().min(32);
        let old = std::mem::replace(&mut self.slots, vec![0; 1 << bits]);
        self.shift = 32 - bits;
        let mask = self.slots.len() - 1;
        for slot in old.into_iter().filter(|&s| s != 0) {
            let mut i = self.home((slot >> 32) as u32);
            while self.slots[i] != 0 {
                i = (i + 1) & mask;
            }
            self.slots[i] = slot;
        }
    }

    /// The positions in `hashes`, each with its key's tag (for
    /// [`SymbolTable::find_or_insert_tag`]), in the order in which to look them up or insert
    /// them so
    /// that the table is read and written from start to end rather than all over: by home
    /// slot, roughly (a counting sort on the home's top 16 bits at most, so that a sort of a
    /// million keys stays in the cache), and in their own order among keys with the same
    /// home, so that of two equal keys the first is still inserted first. `order` is
    /// overwritten; `counts` is working memory. The tags go with the positions so that the
    /// caller reads them in order too.
    ///
    /// A big table is far bigger than the caches, and each lookup in key order would cost a
    /// cache and TLB miss: in slot order they cost a pass over the table. A table that fits
    /// in the cache (under [`SORTED_FROM`] slots) is cheaper to use in the keys' own order,
    /// which this then gives.
    pub(crate) fn slot_order(
        &self,
        hashes: &[u64],
        order: &mut Vec<(u32, u32)>,
        counts: &mut Vec<u32>,
    ) {
        order.clear();
        if self.slots.len() < SORTED_FROM {
            order.extend(
                hashes
                    .iter()
                    .enumerate()
                    .map(|(i, &h)| (Self::tag(h), i as u32)),
            );
            return;
        }
        order.resize(hashes.len(), (0, 0));
        let bits = match self.slots.len() {
            0 => 0,
            n => n.trailing_zeros().min(16),
        };
        let bucket = |tag: u32| {
            if bits == 0 {
                0
            } else {
                (tag >> (32 - bits)) as usize
            }
        };
        counts.clear();
        counts.resize((1 << bits) + 1, 0);
        for &h in hashes {
            counts[bucket(Self::tag(h)) + 1] += 1;
        }
        for b in 1..counts.len() {
            counts[b] += counts[b - 1];
        }
        for (i, &h) in hashes.iter().enumerate() {
            let tag = Self::tag(h);
            let at = &mut counts[bucket(tag)];
            order[*at as usize] = (tag, i as u32);
            *at += 1;
        }
    }

    /// The symbol for which `is` holds among those of this hash, if any.
    #[inline]
    pub(crate) fn find(&self, hash: u64, is: impl Fn(u32) -> bool) -> Option<u32> {
        if self.slots.is_empty() {
            return None;
        }
        let tag = Self::tag(hash);
        let mask = self.slots.len() - 1;
        let mut i = self.home(tag);
        loop {
            let slot = self.slots[i];
            if slot == 0 {
                return None;
            }
            let symbol = (slot as u32).wrapping_sub(1);
            if (slot >> 32) as u32 == tag && is(symbol) {
                return Some(symbol);
            }
            i = (i + 1) & mask;
        }
    }

    /// The symbol for which `is` holds, or else `new`, inserted.
    #[inline]
    pub(crate) fn find_or_insert(
        &mut self,
        hash: u64,
        new: u32,
        is: impl Fn(u32) -> bool,
    ) -> Found {
        self.find_or_insert_tag(Self::tag(hash), new, is)
    }

    /// [`SymbolTable::find_or_insert`] for a key whose tag [`SymbolTable::slot_order`] gave.
    #[inline]
    pub(crate) fn find_or_insert_tag(
        &mut self,
        tag: u32,
        new: u32,
        is: impl Fn(u32) -> bool,
    ) -> Found {
        self.reserve(1);
        let mask = self.slots.len() - 1;
        let mut i = self.home(tag);
        loop {
            let slot = self.slots[i];
            if slot == 0 {
                self.slots[i] = u64::from(tag) << 32 | (u64::from(new) + 1);
                self.len += 1;
                return Found::New;
            }
            let symbol = (slot as u32).wrapping_sub(1);
            if (slot >> 32) as u32 == tag && is(symbol) {
                return Found::Old(symbol);
            }
            i = (i + 1) & mask;
        }
    }

    /// Removes `symbol`, whose key hashes to `hash`, if it is there.
    pub(crate) fn remove(&mut self, hash: u64, symbol: u32) {
        let Some(mut hole) = self.position(hash, symbol) else {
            return;
        };
        // Backward-shift deletion: move up every later slot of the run that may sit in the
        // hole (its home is not between the hole and it), so no probe stops short.
        let mask = self.slots.len() - 1;
        self.slots[hole] = 0;
        self.len -= 1;
        let mut j = hole;
        loop {
            j = (j + 1) & mask;
            let slot = self.slots[j];
            if slot == 0 {
                return;
            }
            let home = self.home((slot >> 32) as u32);
            let stays = if hole <= j {
                hole < home && home <= j
            } else {
                hole < home || home <= j
            };
            if !stays {
                self.slots[hole] = slot;
                self.slots[j] = 0;
                hole = j;
            }
        }
    }

    fn position(&self, hash: u64, symbol: u32) -> Option<usize> {
        if self.slots.is_empty() {
            return None;
        }
        let tag = Self::tag(hash);
        let want = u64::from(tag) << 32 | (u64::from(symbol) + 1);
        let mask = self.slots.len() - 1;
        let mut i = self.home(tag);
        loop {
            match self.slots[i] {
                0 => return None,
                slot if slot == want => return Some(i),
                _ => i = (i + 1) & mask,
            }
        }
    }
}

/// Names indexed by `u32`, with lookup by text. Insertion keeps the first index of a name.
///
/// The hash table holds one *symbol* per distinct name, and `first` maps a symbol to the
/// index of the name's first entry. The checker builds the table as its symbol table (where
/// a symbol is first a declaration, before any joint has its name), then hands it over with
/// the names: a big figure's names are hashed into one table, once.
#[derive(Clone, Default)]
pub struct NameTable {
    text: String,
    ends: Vec<u32>,
    index: SymbolTable,
    first: Vec<u32>,
}

impl std::fmt::Debug for NameTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

/// The hash of a name in every table of names: the checker's symbol table becomes the
/// figure's [`NameTable`] index, so both hash alike.
pub(crate) fn hash(name: &str) -> u64 {
    rustc_hash::FxBuildHasher.hash_one(name)
}

/// The name at `index` of `text` split at `ends`.
#[inline]
fn name_at<'t>(text: &'t str, ends: &[u32], index: u32) -> &'t str {
    let i = index as usize;
    let start = if i == 0 { 0 } else { ends[i - 1] as usize };
    &text[start..ends[i] as usize]
}

impl NameTable {
    pub fn with_capacity(names: usize, bytes: usize) -> NameTable {
        NameTable {
            text: String::with_capacity(bytes),
            ends: Vec::with_capacity(names),
            index: SymbolTable::with_capacity(names),
            first: Vec::with_capacity(names),
        }
    }

    /// Room for names that [`NameTable::push_unindexed`] appends, without a lookup index
    /// until [`NameTable::set_index`] gives one.
    pub(crate) fn unindexed_with_capacity(names: usize, bytes: usize) -> NameTable {
        NameTable {
            text: String::with_capacity(bytes),
            ends: Vec::with_capacity(names),
            index: SymbolTable::default(),
            first: Vec::new(),
        }
    }

    pub fn len(&self) -> usize {
        self.ends.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// The name at `index`.
    pub fn get(&self, index: u32) -> &str {
        name_at(&self.text, &self.ends, index)
    }

    /// The index of the first entry with this name.
    pub fn lookup(&self, name: &str) -> Option<u32> {
        let (text, ends, first) = (&self.text, &self.ends, &self.first);
        self.index
            .find(hash(name), |s| {
                name_at(text, ends, first[s as usize]) == name
            })
            .map(|s| first[s as usize])
    }

    /// Appends a name and returns its index, and the index of an earlier entry with the same
    /// name if there is one (which lookups keep returning).
    pub fn push(&mut self, name: &str) -> (u32, Option<u32>) {
        let index = self.ends.len() as u32;
        let NameTable {
            text,
            ends,
            index: table,
            first,
        } = self;
        let symbol = first.len() as u32;
        let get = |s: u32| name_at(text, ends, first[s as usize]);
        let earlier = match table.find_or_insert(hash(name), symbol, |s| get(s) == name) {
            Found::Old(s) => Some(first[s as usize]),
            Found::New => None,
        };
        if earlier.is_none() {
            first.push(index);
        }
        text.push_str(name);
        ends.push(text.len() as u32);
        (index, earlier)
    }

    /// Appends a name without indexing it: the caller gives the index later.
    #[inline]
    pub(crate) fn push_unindexed(&mut self, name: &str) {
        self.text.push_str(name);
        self.ends.push(self.text.len() as u32);
    }

    /// Installs the lookup index of names appended with [`NameTable::push_unindexed`]: a
    /// table of symbols hashed with [`hash`], each mapped by `first` to the index of the
    /// first entry with its name, one symbol for every distinct name and no other. `first`
    /// may hold entries for symbols not in the table.
    pub(crate) fn set_index(&mut self, index: SymbolTable, first: Vec<u32>) {
        self.index = index;
        self.first = first;
    }

    pub fn iter(&self) -> impl Iterator<Item = &str> + '_ {
        (0..self.len() as u32).map(move |i| self.get(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slot_order_sorts_a_big_table_stably() {
        let mut hashes: Vec<u64> = (0..300_000u64)
            .map(|i| hash(&format!("n{}", i % 200_000)))
            .collect();
        hashes.push(hashes[7]);
        let (mut order, mut counts) = (Vec::new(), Vec::new());
        let small = SymbolTable::with_capacity(10);
        small.slot_order(&hashes, &mut order, &mut counts);
        assert!(order.iter().enumerate().all(|(k, &(_, i))| k == i as usize));
        let table = SymbolTable::with_capacity(hashes.len());
        assert!(table.slots.len() >= SORTED_FROM);
        table.slot_order(&hashes, &mut order, &mut counts);
        let mut seen = vec![false; hashes.len()];
        for &(tag, i) in &order {
            assert_eq!(tag, SymbolTable::tag(hashes[i as usize]));
            assert!(!std::mem::replace(&mut seen[i as usize], true));
        }
        assert!(seen.iter().all(|&s| s));
        // By the home's top 16 bits; in their own order within a bucket.
        for pair in order.windows(2) {
            let ((a, i), (b, j)) = (pair[0], pair[1]);
            assert!(a >> 16 < b >> 16 || (a >> 16 == b >> 16 && i < j));
        }
    }

    #[test]
    fn first_entry_wins() {
        let mut names = NameTable::default();
        assert_eq!(names.push("knee"), (0, None));
        assert_eq!(names.push("hip"), (1, None));
        assert_eq!(names.push("knee"), (2, Some(0)));
        assert_eq!(names.lookup("knee"), Some(0));
        assert_eq!(names.lookup("hip"), Some(1));
        assert_eq!(names.lookup("ankle"), None);
        assert_eq!(names.get(2), "knee");
        assert_eq!(names.iter().collect::<Vec<_>>(), ["knee", "hip", "knee"]);
    }
}
