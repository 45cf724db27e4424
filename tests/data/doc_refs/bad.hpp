// Probe for doc_refs_catch: every reference here is broken, one kind a line.
// The loop (DESIGN "One loop, two sides") cites the old design document.
// A missing document: docs/NO_SUCH_PAGE.md.
// A missing section: docs/ARCHITECTURE.md "No such section".
// A missing section over a line break: results/README.md "The paper's
// claims nowhere".
// A missing row: FIDELITY.md row 999.
