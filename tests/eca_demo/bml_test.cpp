// tests/eca_demo/bml_test.cpp — BML 1.0 input: the shipped lexicon is the standard's
// list, every behaviour and sync-point form parses to the right absolute times, every
// refusal names file and line, and the player issues the right runtime calls at the
// right times on a real Expresser (checked on its weights and blend amounts).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <fstream>
#include <sstream>
#include <algorithm>
#include <string>
#include <vector>

#include "bml.hpp"
#include "bml_player.hpp"
#include "mien/liveliness.hpp"
#include "speech.hpp"
#include "shipped_data.hpp"
#include "test_banks.hpp"

namespace mien::eca {
namespace {

using testdata::shipped;

constexpr const char* kHead =
    R"(<bml id="b1" xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:mien="urn:mien:bml:1">)";

std::string block(const std::string& body) { return std::string(kHead) + "\n" + body + "\n</bml>\n"; }

std::string error_of(const std::string& text) {
  try {
    parse_bml(text, "b.bml");
  } catch (const BmlError& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_times(const FaceBehaviour& b, float st, float ap, float rl, float en) {
  EXPECT_NEAR(b.times.start, st, 1e-5f) << b.id << " start";
  EXPECT_NEAR(b.times.attack_peak, ap, 1e-5f) << b.id << " attackPeak";
  EXPECT_NEAR(b.times.relax, rl, 1e-5f) << b.id << " relax";
  EXPECT_NEAR(b.times.end, en, 1e-5f) << b.id << " end";
}

TEST(BmlLexicon, IsExactlyTheBml10LexemeListWithAReasonPerRow) {
  const std::set<std::string> bml10 = {
      "OBLIQUE_BROWS",       "RAISE_BROWS",          "RAISE_LEFT_BROW",         "RAISE_RIGHT_BROW",
      "LOWER_BROWS",         "LOWER_LEFT_BROW",      "LOWER_RIGHT_BROW",        "LOWER_MOUTH_CORNERS",
      "LOWER_LEFT_MOUTH_CORNER", "LOWER_RIGHT_MOUTH_CORNER", "RAISE_MOUTH_CORNERS", "RAISE_RIGHT_MOUTH_CORNER",
      "RAISE_LEFT_MOUTH_CORNER", "OPEN_MOUTH",       "OPEN_LIPS",               "WIDEN_EYES",
      "CLOSE_EYES"};
  std::set<std::string> names;
  for (const Lexeme& l : lexicon()) {
    names.insert(l.name);
    ASSERT_FALSE(l.aus.empty()) << l.name;
    for (const LexemeAu& a : l.aus) {
      EXPECT_FALSE(a.reason.empty()) << l.name;
      EXPECT_GT(a.weight, 0.0f);
      EXPECT_LE(a.weight, 1.0f);
      // Every AU the lexicon uses is one of the default bank's controls.
      const auto& c = bank::default_controls();
      EXPECT_NE(std::find(c.begin(), c.end(), "AU" + std::to_string(a.au)), c.end()) << l.name << " AU" << a.au;
    }
  }
  EXPECT_EQ(names, bml10);
  // Sided lexemes are sided, and name the AU the standard describes.
  const Lexeme* left = find_lexeme("raise_left_brow");
  ASSERT_NE(left, nullptr);
  for (const LexemeAu& a : left->aus) EXPECT_EQ(a.side, Side::Left);
  EXPECT_EQ(find_lexeme("RAISE_MOUTH_CORNERS")->aus.at(0).au, 12);
  EXPECT_EQ(find_lexeme("CLOSE_EYES")->aus.at(0).au, 43);
  EXPECT_EQ(find_lexeme("SMILE"), nullptr) << "not a BML 1.0 lexeme";
}

TEST(BmlLexicon, BrokenRowsNameFileAndLine) {
  auto err = [](const std::string& text) {
    try {
      parse_lexicon(text, "l.tsv");
    } catch (const BmlError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(err("# c\nRAISE_BROWS\t1\tBOTH\t1.0\n"), "l.tsv:2: a row is LEXEME<tab>AU<tab>SIDE<tab>WEIGHT<tab>REASON, got 4 fields");
  EXPECT_EQ(err("RAISE_BROWS\t100\tBOTH\t1\tx\n"), "l.tsv:1: AU must be an integer in 1..99, got \"100\"");
  EXPECT_EQ(err("RAISE_BROWS\t1\tUP\t1\tx\n"), "l.tsv:1: side must be BOTH, LEFT or RIGHT, got \"UP\"");
  EXPECT_EQ(err("RAISE_BROWS\t1\tBOTH\t0\tx\n"), "l.tsv:1: weight must be a number in (0, 1], got \"0\"");
  EXPECT_EQ(err("raise\t1\tBOTH\t1\tx\n"), "l.tsv:1: lexeme \"raise\" is not an upper-case name");
  EXPECT_EQ(err("A\t1\tBOTH\t1\tx\nA\t1\tBOTH\t0.5\ty\n"), "l.tsv:2: A lists AU1 BOTH twice");
  EXPECT_EQ(err("# only comments\n"), "l.tsv:2: the lexicon has no rows");
}

TEST(Bml, ParsesEveryBehaviourAndSyncPointForm) {
  const auto blocks = parse_bml(block(R"(
  <faceLexeme id="f1" lexeme="RAISE_BROWS" amount="0.5" start="1" attackPeak="1.5" relax="3" end="4"/>
  <faceFacs id="a1" au="12" side="LEFT" amount="0.25" start="f1:relax" end="f1:end+1.5"/>
  <faceFacs id="a2" au="6" start=" f1:attackPeak - 0.5 " attackPeak="b1:f1:relax" relax="a1:end-0.5" end="a1:end"/>
  <mien:emotion id="e1" emotion="happy" intensity="0.8" start="f1:relax+0.5" end="6"/>
  <mien:emotion id="e2" emotion="Anger" amount="0.3" mode="blend" start="0.5" attackPeak="1" relax="2" end="2.5"/>
  <faceLexeme lexeme="close_eyes" start="e2:end"/>)"),
                              "b.bml");
  ASSERT_EQ(blocks.size(), 1u);
  const BmlBlock& b = blocks[0];
  EXPECT_EQ(b.id, "b1");
  ASSERT_EQ(b.behaviours.size(), 6u);
  const auto& f1 = b.behaviours[0];
  EXPECT_EQ(f1.kind, BehaviourKind::Lexeme);
  EXPECT_EQ(f1.lexeme, "RAISE_BROWS");
  EXPECT_FLOAT_EQ(f1.amount, 0.5f);
  EXPECT_EQ(f1.line, 3);
  expect_times(f1, 1, 1.5f, 3, 4);
  const auto& a1 = b.behaviours[1];
  EXPECT_EQ(a1.kind, BehaviourKind::Facs);
  EXPECT_EQ(a1.au, 12);
  EXPECT_EQ(a1.side, Side::Left);
  EXPECT_FLOAT_EQ(a1.amount, 0.25f);
  expect_times(a1, 3, 3.3f, 5.1f, 5.5f);  // defaults between the referenced start and end
  const auto& a2 = b.behaviours[2];
  EXPECT_EQ(a2.side, Side::Both);
  EXPECT_FLOAT_EQ(a2.amount, 0.5f) << "amount defaults to 0.5, as BML 1.0's reference parser";
  expect_times(a2, 1, 3, 5, 5.5f);  // spaces around the offset, a block-qualified reference
  const auto& e1 = b.behaviours[3];
  EXPECT_EQ(e1.kind, BehaviourKind::Emotion);
  EXPECT_EQ(e1.emotion, Emotion::Happiness);
  EXPECT_EQ(e1.mode, EmotionMode::Express);
  EXPECT_FLOAT_EQ(e1.amount, 0.8f);
  expect_times(e1, 3.5f, 3.8f, 5.6f, 6);
  const auto& e2 = b.behaviours[4];
  EXPECT_EQ(e2.emotion, Emotion::Anger);
  EXPECT_EQ(e2.mode, EmotionMode::Blend);
  EXPECT_FLOAT_EQ(e2.amount, 0.3f);
  expect_times(e2, 0.5f, 1, 2, 2.5f);
  const auto& last = b.behaviours[5];
  EXPECT_EQ(last.lexeme, "CLOSE_EYES") << "lexemes match case-insensitively, stored canonical";
  EXPECT_TRUE(last.id.empty());
  expect_times(last, 2.5f, 2.8f, 4.1f, 4.5f);
  EXPECT_FLOAT_EQ(b.duration(), 6.0f);
}

TEST(Bml, MissingSyncPointsTakeTheDocumentedDefaults) {
  const auto blocks = parse_bml(block(R"(
  <faceLexeme id="d0" lexeme="OPEN_LIPS"/>
  <faceLexeme id="d1" lexeme="OPEN_LIPS" start="1"/>
  <faceLexeme id="d2" lexeme="OPEN_LIPS" end="1"/>
  <faceLexeme id="d3" lexeme="OPEN_LIPS" end="0.4"/>
  <faceLexeme id="d4" lexeme="OPEN_LIPS" relax="3"/>
  <faceLexeme id="d5" lexeme="OPEN_LIPS" attackPeak="5"/>
  <faceLexeme id="d6" lexeme="OPEN_LIPS" attackPeak="d6:start+0.2"/>
  <faceLexeme id="d7" lexeme="OPEN_LIPS" relax="d7:end-0.5"/>
  <faceLexeme id="d8" lexeme="OPEN_LIPS" start="2" attackPeak="4.5"/>)"),
                                "b.bml");
  const auto& v = blocks.at(0).behaviours;
  ASSERT_EQ(v.size(), 9u);
  expect_times(v[0], 0, 0.3f, 1.6f, 2);          // start 0, end start + 2, attack 0.3, decay 0.4
  expect_times(v[1], 1, 1.3f, 2.6f, 3);
  expect_times(v[2], 0, 0.3f, 0.6f, 1);
  expect_times(v[3], 0, 0.2f, 0.2f, 0.4f);       // a short behaviour: each at most half of it
  expect_times(v[4], 0, 0.3f, 3, 3.4f);          // relax given: end = relax + 0.4
  expect_times(v[5], 4.7f, 5, 6.3f, 6.7f);       // attackPeak given: start = attackPeak - 0.3
  expect_times(v[6], 0, 0.2f, 1.6f, 2);          // a reference to its own start: start stays 0
  expect_times(v[7], 0, 0.3f, 1.5f, 2);          // a reference to its own end: end = start + 2
  expect_times(v[8], 2, 4.5f, 4.5f, 4.9f);       // end never before attackPeak + 0.4
}

TEST(Bml, SeveralBlocksPerDocumentEachWithItsOwnIds) {
  const std::string two = block(R"(<faceLexeme id="x" lexeme="WIDEN_EYES" start="1"/>)") +
                          R"(<bml id="b2" xmlns="http://www.bml-initiative.org/bml/bml-1.0">
  <faceLexeme id="x" lexeme="LOWER_BROWS" start="2" end="x:start+1"/>
</bml>)";
  const auto blocks = parse_bml(two, "b.bml");
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[1].id, "b2");
  EXPECT_EQ(blocks[1].line, 4);
  expect_times(blocks[1].behaviours.at(0), 2, 2.3f, 2.6f, 3);
  // Without xmlns the block is still read (BML 1.0 asks for it; the parser does not insist).
  EXPECT_EQ(parse_bml(R"(<bml id="q"><faceFacs au="1"/></bml>)", "b.bml").at(0).behaviours.size(), 1u);
  // faceFacs also in BML 1.0's core-extensions namespace, as its reference parser has it.
  const auto ext = parse_bml(block(R"(<ext:faceFacs xmlns:ext="http://www.bml-initiative.org/bml/coreextensions-1.0" au="9"/>
  <faceFacs xmlns="http://www.bml-initiative.org/bml/coreextensions-1.0" au="10"/>)"), "b.bml");
  ASSERT_EQ(ext.at(0).behaviours.size(), 2u);
  EXPECT_EQ(ext[0].behaviours[0].au, 9);
  EXPECT_EQ(ext[0].behaviours[1].au, 10);
}

TEST(Bml, ShippedGreetingParses) {
  const auto blocks = parse_bml(shipped("greeting.bml"), "greeting.bml");
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].id, "greeting");
  std::set<BehaviourKind> kinds;
  for (const auto& b : blocks[0].behaviours) kinds.insert(b.kind);
  EXPECT_EQ(kinds.size(), 3u) << "faceLexeme, faceFacs and mien:emotion";
  const FaceBehaviour& smile = blocks[0].behaviours.at(2);
  EXPECT_EQ(smile.id, "smile");
  expect_times(smile, 0.5f, 0.8f, 2.6f, 3.0f);
  const FaceBehaviour& glad = blocks[0].behaviours.at(1);
  expect_times(glad, 0.25f, 0.65f, 2.6f, 3.0f);
}

TEST(Bml, DocumentsThatLeaveNothingToPerformAreRefusedNamingFileAndLine) {
  struct Case {
    std::string text, want;
  };
  std::string many_blocks;
  for (int i = 0; i <= static_cast<int>(kMaxBmlBlocks); ++i) many_blocks += "<bml id=\"b" + std::to_string(i) + "\"/>\n";
  std::string many_behaviours = std::string(kHead) + "\n";
  for (std::size_t i = 0; i <= kMaxBmlBehaviours; ++i) many_behaviours += "<gesture/>";
  many_behaviours += "</bml>";
  std::string many_attributes = "<bml id=\"b\">\n<faceLexeme lexeme=\"RAISE_BROWS\"";
  for (std::size_t i = 0; i <= kMaxBmlAttributes; ++i) many_attributes += " a" + std::to_string(i) + "=\"1\"";
  many_attributes += "/></bml>";
  const Case cases[] = {
      {"", "b.bml:1: the document is empty (expected <bml> blocks)"},
      {"<bml id=\"b1\">\n<faceLexeme lexeme=\"RAISE_BROWS\">\n</bml>", "b.bml:2: bad XML: this element is not closed by its own closing tag"},
      {"<bml id=\"b1\">\n\n<faceLexeme lexeme=\"RAISE_BROWS\" amount=1/></bml>", "b.bml:3: bad XML: malformed or repeated attribute"},
      {"<!-- nothing -->", "b.bml:1: no <bml> block"},
      {"<speech id=\"s\"/>", "b.bml:1: no <bml> block"},
      {"<?xml version=\"1.0\"?>\n<!DOCTYPE bml [\n<!ENTITY x \"y\">\n]>\n<bml id=\"b\"/>",
       "b.bml:2: a DOCTYPE declaration: BML is read without DTDs or entities; remove the <!DOCTYPE ...> part"},
      {many_attributes, "b.bml:2: an element has more than 64 attributes (the limit per element)"},
      {many_blocks, "b.bml:101: more than 100 <bml> blocks (the limit per document)"},
      {many_behaviours, "b.bml:2: block \"b1\" has more than 1000 behaviours (the limit per block)"},
      {block("<faceFacs au=\"1\" start=\"0\" end=\"400\"/>") + "<bml id=\"b2\">\n<faceFacs au=\"1\" start=\"0\" end=\"400\"/></bml>",
       "b.bml:4: the performance would last more than 600 s (the limit for all blocks together)"},
      {block("<faceFacs au=\"1\" start=\"7200\"/>"), "b.bml:2: start \"7200\" is more than 600 s (the limit for a sync point)"},
      {block("<faceFacs id=\"a\" au=\"1\" end=\"500\"/><faceFacs au=\"1\" start=\"a:end+200\"/>"),
       "b.bml:2: start resolves to more than 600 s (the limit for a sync point)"},
  };
  for (const Case& c : cases) EXPECT_EQ(error_of(c.text), c.want) << c.text.substr(0, 200);
  EXPECT_EQ(error_of(std::string(kMaxBmlBytes + 1, ' ')), "b.bml:1: the document is 4194305 bytes, more than 4194304 (the limit for BML)");
}

// Every warning of every block, as the feedback prints them.
std::vector<std::string> warnings_of(const std::string& text, const BmlOptions& options = {}) {
  std::vector<std::string> out;
  for (const BmlBlock& b : parse_bml(text, "b.bml", options))
    for (const BmlWarning& w : b.warnings) out.push_back(w.text());
  return out;
}

TEST(Bml, WhatMienCannotPerformIsSkippedWithOneWarningNamingFileLineAndElement) {
  struct Case {
    std::string text, want;
    std::size_t left = 0;  // behaviours left to perform
    std::size_t count = 1; // warnings
  };
  const Case cases[] = {
      {"<bml/>", "b.bml:1: <bml> has no id (BML 1.0 requires one); called \"bml1\""},
      {"<bml id=\"b1\" xmlns=\"http://example.org\"/>",
       "b.bml:1: <bml> is in namespace \"http://example.org\", not BML 1.0's \"http://www.bml-initiative.org/bml/bml-1.0\"; read as BML 1.0"},
      {block("<gaze id=\"g\" target=\"x\"/>"), "b.bml:2: <gaze> skipped: unknown target \"x\" (the scene has no targets)"},
      {block("<gesture id=\"g\" lexeme=\"BEAT\"/>"),
       "b.bml:2: <gesture> skipped: mien performs faces, gaze, head nods/shakes/tilts, speech and blinks, not <gesture>"},
      {block("<mien:smile/>"), "b.bml:2: <mien:smile> skipped: unknown mien extension (mien's are <mien:emotion>, <mien:blink>)"},
      {block("<x:emotion xmlns:x=\"urn:other\" emotion=\"anger\"/>"),
       "b.bml:2: <x:emotion> skipped: an extension in namespace \"urn:other\" that mien does not know"},
      {block("<m:emotion emotion=\"anger\"/>"),
       "b.bml:2: <m:emotion> skipped: its prefix \"m\" is bound to no namespace; an extension mien does not know"},
      {block("\n<faceLexeme lexeme=\"SMILE\"/>"),
       "b.bml:3: <faceLexeme> skipped: unknown lexeme \"SMILE\" (BML 1.0 lexemes: OBLIQUE_BROWS, RAISE_BROWS, RAISE_LEFT_BROW, "
       "RAISE_RIGHT_BROW, LOWER_BROWS, LOWER_LEFT_BROW, LOWER_RIGHT_BROW, LOWER_MOUTH_CORNERS, LOWER_LEFT_MOUTH_CORNER, "
       "LOWER_RIGHT_MOUTH_CORNER, RAISE_MOUTH_CORNERS, RAISE_RIGHT_MOUTH_CORNER, RAISE_LEFT_MOUTH_CORNER, OPEN_MOUTH, "
       "OPEN_LIPS, WIDEN_EYES, CLOSE_EYES)"},
      {block("<faceLexeme amount=\"0.5\"/>"), "b.bml:2: <faceLexeme> skipped: no lexeme"},
      {block("<faceFacs au=\"12.5\"/>"), "b.bml:2: <faceFacs> skipped: au must be an integer in 1..99, got \"12.5\""},
      {block("<faceFacs au=\"0\"/>"), "b.bml:2: <faceFacs> skipped: au must be an integer in 1..99, got \"0\""},
      {block("<faceFacs au=\"100\"/>"), "b.bml:2: <faceFacs> skipped: au must be an integer in 1..99, got \"100\""},
      {block("<faceFacs/>"), "b.bml:2: <faceFacs> skipped: no au"},
      {block("<faceFacs au=\"1\" side=\"up\"/>"), "b.bml:2: <faceFacs> skipped: side must be LEFT, RIGHT or BOTH, got \"up\""},
      {block("<faceFacs au=\"1\" amount=\"1.5\"/>"), "b.bml:2: <faceFacs> skipped: amount must be a number in [0, 1], got \"1.5\""},
      {block("<faceFacs au=\"1\" amount=\"-0.1\"/>"), "b.bml:2: <faceFacs> skipped: amount must be a number in [0, 1], got \"-0.1\""},
      {block("<faceFacs au=\"1\" amount=\"lots\"/>"), "b.bml:2: <faceFacs> skipped: amount must be a number in [0, 1], got \"lots\""},
      {block("<faceFacs au=\"1\" speed=\"2\"/>"), "b.bml:2: <faceFacs> attribute \"speed\" ignored", 1},
      {block("<faceFacs au=\"1\"><faceFacs au=\"2\"/></faceFacs>"), "b.bml:2: <faceFacs> child elements ignored (<faceFacs>, ...)", 1},
      {block("<mien:emotion emotion=\"contempt\"/>"),
       "b.bml:2: <mien:emotion> skipped: unknown emotion \"contempt\" (happiness, sadness, anger, fear, surprise, disgust)"},
      {block("<mien:emotion emotion=\"neutral\"/>"),
       "b.bml:2: <mien:emotion> skipped: unknown emotion \"neutral\" (happiness, sadness, anger, fear, surprise, disgust)"},
      {block("<mien:emotion/>"), "b.bml:2: <mien:emotion> skipped: no emotion"},
      {block("<mien:emotion emotion=\"fear\" mode=\"mix\"/>"), "b.bml:2: <mien:emotion> skipped: mode must be express or blend, got \"mix\""},
      {block("<mien:emotion emotion=\"fear\" intensity=\"0.5\" amount=\"0.5\"/>"),
       "b.bml:2: <mien:emotion> skipped: both intensity and amount; give one"},
      {block("<mien:emotion emotion=\"fear\" intensity=\"2\"/>"),
       "b.bml:2: <mien:emotion> skipped: intensity must be a number in [0, 1], got \"2\""},
      {block("<faceFacs au=\"1\" start=\"soon\"/>"),
       "b.bml:2: <faceFacs> skipped: start must be seconds or a sync reference like f1:relax+0.5, got \"soon\""},
      {block("<faceFacs au=\"1\" start=\"-1\"/>"), "b.bml:2: <faceFacs> skipped: start \"-1\" is before the block's start"},
      {block("<faceFacs id=\"a\" au=\"1\"/>\n<faceFacs au=\"2\" start=\"x:end\"/>"),
       "b.bml:3: <faceFacs> dropped: start \"x:end\" refers to \"x\", which is no behaviour of block \"b1\"", 1},
      {block("<faceFacs id=\"a\" au=\"1\"/>\n<faceFacs au=\"2\" start=\"a:ready2\"/>"),
       "b.bml:3: <faceFacs> dropped: start \"a:ready2\" names sync point \"ready2\", which <faceFacs> has not (it has start, "
       "attackPeak, relax, end)", 1},
      {block("<faceFacs id=\"a\" au=\"1\"/>\n<faceFacs au=\"2\" start=\"a:end*2\"/>"),
       "b.bml:3: <faceFacs> skipped: start \"a:end*2\": after the sync point comes +seconds or -seconds", 1},
      {block("<faceFacs id=\"a\" au=\"1\"/>\n<faceFacs au=\"2\" start=\"a:end+-1\"/>"),
       "b.bml:3: <faceFacs> skipped: start \"a:end+-1\": give a negative offset as id:sync-0.5", 1},
      {block("<faceFacs id=\"a\" au=\"1\"/>\n<faceFacs au=\"2\" start=\"other:a:end\"/>"),
       "b.bml:3: <faceFacs> skipped: start \"other:a:end\" refers to block \"other\"; mien resolves references within the "
       "block (\"b1\") only", 1},
      {block("<faceFacs id=\"a\" au=\"1\"/>\n<faceFacs au=\"2\" start=\"a::end\"/>"),
       "b.bml:3: <faceFacs> skipped: start \"a::end\" has an empty part", 1},
      {block("<faceFacs id=\"a\" au=\"1\"/>\n<faceFacs au=\"2\" start=\"a:start-1\"/>"),
       "b.bml:3: <faceFacs> dropped: start resolves to -1 s, before the block's start", 1},
      {block("<faceFacs id=\"a\" au=\"1\" start=\"b:start\"/>\n<faceFacs id=\"b\" au=\"2\" start=\"a:start\"/>"),
       "b.bml:2: <faceFacs> dropped: sync references form a cycle through \"a\":start", 0, 2},
      {block("<faceFacs id=\"a\" au=\"1\" start=\"a:start+1\"/>"), "b.bml:2: <faceFacs> dropped: sync references form a cycle through \"a\":start"},
      {block("<faceFacs au=\"1\" start=\"3\" end=\"2\"/>"), "b.bml:2: <faceFacs> dropped: end (2 s) is before start (3 s)"},
      {block("<faceFacs au=\"1\" start=\"1\" attackPeak=\"0.5\" end=\"2\"/>"),
       "b.bml:2: <faceFacs> dropped: attackPeak (0.5 s) is before start (1 s)"},
      {block("<faceFacs au=\"1\" attackPeak=\"1\" relax=\"0.5\"/>"), "b.bml:2: <faceFacs> dropped: relax (0.5 s) is before attackPeak (1 s)"},
      {block("<faceFacs au=\"1\" relax=\"3\" end=\"2\"/>"), "b.bml:2: <faceFacs> dropped: end (2 s) is before relax (3 s)"},
      {block("<faceFacs id=\"a\" au=\"1\"/>\n<faceFacs id=\"a\" au=\"2\"/>"),
       "b.bml:3: <faceFacs> skipped: a second behaviour with id \"a\" in block \"b1\"", 1},
      {block("<faceFacs id=\"a:b\" au=\"1\"/>"), "b.bml:2: <faceFacs> skipped: id \"a:b\" is empty or holds ':', '+' or spaces"},
      {block("<faceFacs au=\"1\"/>") + block(""), "b.bml:4: <bml> skipped: a second block with id \"b1\"", 1},
      {block("hello<faceFacs au=\"1\"/>"), "b.bml:2: text \"hello\" in <bml> ignored", 1},
      {"<bml id=\"b1\" composition=\"MIX\"/>", "b.bml:1: <bml> composition must be MERGE, APPEND or REPLACE, got \"MIX\"; ignored"},
      {"<bml id=\"b1\" speed=\"2\"/>", "b.bml:1: <bml> attribute \"speed\" ignored (known: id, characterId, composition)"},
      {block("<faceFacs au=\"1\" id=\"x&#10;y\"/>"), "b.bml:2: <faceFacs> skipped: id \"x\\ny\" is empty or holds ':', '+' or spaces"},
      {block("<faceFacs au=\"\x1b[31m\"/>"), "b.bml:2: <faceFacs> skipped: au must be an integer in 1..99, got \"\\x1b[31m\""},
  };
  for (const Case& c : cases) {
    const auto w = warnings_of(c.text);
    ASSERT_EQ(w.size(), c.count) << c.text << "\n" << ::testing::PrintToString(w);
    EXPECT_EQ(w.at(0), c.want) << c.text;
    for (const std::string& x : w) EXPECT_EQ(x.find_first_of("\r\n\x1b"), std::string::npos) << x;
    std::size_t left = 0;
    for (const BmlBlock& b : parse_bml(c.text, "b.bml")) left += b.behaviours.size();
    EXPECT_EQ(left, c.left) << c.text;
  }
}

TEST(Bml, ErrorsCarryTheirParts) {
  try {
    parse_bml(block("\n\n<faceFacs au=\"1\">"), "dir/f.bml");
    FAIL() << "no error";
  } catch (const BmlError& e) {
    EXPECT_EQ(e.file, "dir/f.bml");
    EXPECT_EQ(e.line, 4);
    EXPECT_EQ(e.message, "bad XML: this element is not closed by its own closing tag");
  }
}

// ---- the player ------------------------------------------------------------------------

struct Rig {
  test::Blob blob;
  Bank bank;
  LayeredExpresser face;
  explicit Rig(test::Blob from = test::prototype_blob(3, 2)) : blob(std::move(from)) {
    auto b = blob.open();
    EXPECT_TRUE(b.ok()) << b.error().what();
    bank = b.value();
    auto f = LayeredExpresser::create(bank);
    EXPECT_TRUE(f.ok()) << f.error().what();
    face = f.value();
  }
  float w(const char* control) const { return face.weights()[static_cast<std::size_t>(bank.find_control(control))]; }
};

// Plays `player` at 30 fps up to `until`, calling `at(t)` after each frame (t = the time
// the weights now show).
template <class F>
void play(BmlPlayer& player, Expresser& face, float until, F at) {
  const float dt = 1.0f / 30.0f;
  for (int k = 0; static_cast<float>(k) * dt < until; ++k) {
    player.advance(static_cast<float>(k) * dt);
    face.update(dt);
    at(static_cast<float>(k + 1) * dt);
  }
}

BmlBlock one(const std::string& body) { return parse_bml(block(body), "b.bml").at(0); }

TEST(BmlPlayer, LexemeDrivesItsAusUpAtStartAndDownAtRelax) {
  Rig r;
  BmlPlayer p(one(R"(<faceLexeme id="f" lexeme="RAISE_BROWS" amount="0.8" start="0.5" attackPeak="1" relax="2" end="2.5"/>)"),
              r.face, r.bank);
  EXPECT_TRUE(p.warnings().empty());
  const std::size_t au1 = static_cast<std::size_t>(r.bank.find_control("AU1"));
  const std::size_t au2 = static_cast<std::size_t>(r.bank.find_control("AU2"));
  p.advance(0.49f);
  EXPECT_TRUE(p.calls().empty()) << "nothing before start";
  p.advance(0.5f);
  ASSERT_EQ(p.calls().size(), 2u);
  for (const PlayerCall& c : p.calls()) {
    EXPECT_EQ(c.kind, PlayerCall::Kind::Drive);
    EXPECT_FLOAT_EQ(c.time, 0.5f);
    EXPECT_FLOAT_EQ(c.amount, 0.8f);
    EXPECT_FLOAT_EQ(c.seconds, 0.5f) << "attackPeak - start";
    EXPECT_TRUE(c.ok);
  }
  EXPECT_EQ(p.calls()[0].control, au1);
  EXPECT_EQ(p.calls()[1].control, au2);
  p.advance(2.0f);
  ASSERT_EQ(p.calls().size(), 4u);
  EXPECT_FLOAT_EQ(p.calls()[2].amount, 0.0f);
  EXPECT_FLOAT_EQ(p.calls()[2].seconds, 0.5f) << "end - relax";
  EXPECT_FALSE(p.done()) << "the block ends at 2.5 s";
  p.advance(2.5f);
  EXPECT_EQ(p.calls().size(), 4u);
  EXPECT_TRUE(p.done());
}

TEST(BmlPlayer, WeightsFollowTheSyncPointsOnARealExpresser) {
  Rig r;
  BmlPlayer p(one(R"(<faceLexeme lexeme="RAISE_BROWS" amount="0.8" start="0.5" attackPeak="1" relax="2" end="2.5"/>
  <faceFacs au="12" amount="0.6" start="1" attackPeak="1.2" relax="1.5" end="1.8"/>)"),
              r.face, r.bank);
  float before = -1, peak = -1, held = -1, after = -1, smile_peak = -1, smile_after = -1;
  play(p, r.face, 3.0f, [&](float t) {
    if (std::fabs(t - 0.5f) < 0.01f) before = r.w("AU1");
    if (std::fabs(t - 1.0f) < 0.01f) peak = r.w("AU1");
    if (std::fabs(t - 1.9f) < 0.01f) held = r.w("AU2");
    if (std::fabs(t - 2.6f) < 0.01f) after = r.w("AU1");
    if (std::fabs(t - 1.3f) < 0.01f) smile_peak = r.w("AU12");
    if (std::fabs(t - 1.9f) < 0.01f) smile_after = r.w("AU12");
  });
  EXPECT_NEAR(before, 0.0f, 1e-6f);
  EXPECT_NEAR(peak, 0.8f, 0.02f) << "at attackPeak the amount is reached";
  EXPECT_NEAR(held, 0.8f, 0.02f);
  EXPECT_NEAR(after, 0.0f, 0.01f) << "after end it is released";
  EXPECT_NEAR(smile_peak, 0.6f, 0.02f);
  EXPECT_NEAR(smile_after, 0.0f, 0.01f);
}

TEST(BmlPlayer, LateAdvanceShortensTheEaseSoThePeakStaysOnTime) {
  Rig r;
  BmlPlayer p(one(R"(<faceFacs au="4" amount="1" start="0.1" attackPeak="0.6" relax="1" end="1.5"/>)"), r.face, r.bank);
  p.advance(0.35f);
  ASSERT_EQ(p.calls().size(), 1u);
  EXPECT_NEAR(p.calls()[0].seconds, 0.25f, 1e-5f);
  r.face.update(0.25f);
  EXPECT_NEAR(r.w("AU4"), 1.0f, 1e-4f);
}

TEST(BmlPlayer, OverlappingBehavioursOnOneControlCombineByMax) {
  Rig r;
  BmlPlayer p(one(R"(<faceFacs au="12" amount="0.4" start="0" attackPeak="0.2" relax="3" end="3.2"/>
  <faceLexeme lexeme="RAISE_MOUTH_CORNERS" amount="0.9" start="1" attackPeak="1.2" relax="2" end="2.5"/>)"),
              r.face, r.bank);
  p.advance(10.0f);
  ASSERT_EQ(p.calls().size(), 4u);
  EXPECT_FLOAT_EQ(p.calls()[0].amount, 0.4f);
  EXPECT_FLOAT_EQ(p.calls()[1].amount, 0.9f);
  EXPECT_FLOAT_EQ(p.calls()[2].amount, 0.4f) << "the lexeme relaxes back to the faceFacs' amount, not to 0";
  EXPECT_FLOAT_EQ(p.calls()[2].time, 2.0f);
  EXPECT_FLOAT_EQ(p.calls()[3].amount, 0.0f);
  EXPECT_FLOAT_EQ(p.calls()[3].time, 3.0f);
}

TEST(BmlPlayer, EmotionExpressesAtStartAndRelaxesToNeutral) {
  Rig r;
  BmlPlayer p(one(R"(<mien:emotion emotion="anger" intensity="0.9" start="0.2" end="1.4"/>)"), r.face, r.bank);
  bool angry = false, neutral_after = false;
  play(p, r.face, 3.0f, [&](float t) {
    if (std::fabs(t - 0.6f) < 0.01f) angry = r.face.emotion() == Emotion::Anger && r.face.variant() >= 0;
    if (t > 2.9f) neutral_after = r.face.emotion() == Emotion::Neutral;
  });
  ASSERT_EQ(p.calls().size(), 2u);
  EXPECT_EQ(p.calls()[0].kind, PlayerCall::Kind::Express);
  EXPECT_EQ(p.calls()[0].emotion, Emotion::Anger);
  EXPECT_FLOAT_EQ(p.calls()[0].amount, 0.9f);
  EXPECT_FLOAT_EQ(p.calls()[1].time, 1.0f) << "relax = end - 0.4";
  EXPECT_EQ(p.calls()[1].emotion, Emotion::Neutral);
  EXPECT_TRUE(angry);
  EXPECT_TRUE(neutral_after);
  float sum = 0;
  for (float w : r.face.weights()) sum += w;
  EXPECT_LT(sum, 1e-3f) << "the face is back at neutral";
}

TEST(BmlPlayer, ALaterEmotionIsNotCancelledByAnEarlierOnesRelax) {
  Rig r;
  BmlPlayer p(one(R"(<mien:emotion emotion="anger" start="0" end="2"/>
  <mien:emotion emotion="fear" start="1" end="4"/>)"),
              r.face, r.bank);
  p.advance(3.0f);
  ASSERT_EQ(p.calls().size(), 2u) << "anger's relax at 1.6 s finds fear expressed: no Neutral";
  EXPECT_EQ(r.face.emotion(), Emotion::Fear);
  p.advance(4.0f);
  EXPECT_EQ(p.calls().back().emotion, Emotion::Neutral);
}

TEST(BmlPlayer, BlendModeFadesTheEmotionInAndOut) {
  Rig r;
  r.face.express(Emotion::Sadness, 0.5f);
  BmlPlayer p(one(R"(<mien:emotion emotion="happiness" intensity="0.7" mode="blend" start="0.5" attackPeak="1" relax="2" end="2.5"/>)"),
              r.face, r.bank);
  float early = -1, peak = -1, mid = -1, gone = -1;
  play(p, r.face, 3.0f, [&](float t) {
    if (std::fabs(t - 0.5f) < 0.01f) early = r.face.blend_amount(Emotion::Happiness);
    if (std::fabs(t - 1.0f) < 0.01f) peak = r.face.blend_amount(Emotion::Happiness);
    if (std::fabs(t - 2.25f) < 0.02f) mid = r.face.blend_amount(Emotion::Happiness);
    if (std::fabs(t - 2.6f) < 0.01f) gone = r.face.blend_amount(Emotion::Happiness);
  });
  ASSERT_EQ(p.calls().size(), 2u);
  EXPECT_EQ(p.calls()[0].kind, PlayerCall::Kind::Blend);
  EXPECT_FLOAT_EQ(p.calls()[0].seconds, 0.5f);
  EXPECT_FLOAT_EQ(p.calls()[1].amount, 0.0f);
  EXPECT_FLOAT_EQ(p.calls()[1].seconds, 0.5f);
  EXPECT_NEAR(early, 0.0f, 0.05f);
  EXPECT_NEAR(peak, 0.7f, 0.02f);
  EXPECT_GT(mid, 0.1f);
  EXPECT_LT(mid, 0.6f);
  EXPECT_NEAR(gone, 0.0f, 1e-3f);
  EXPECT_EQ(r.face.emotion(), Emotion::Sadness) << "blend leaves the expressed emotion alone";
}

TEST(BmlPlayer, MissingAusAndSidesAreWarningsNotErrors) {
  // A bank of the first 20 default controls: AU1 .. AU24, no AU25, AU26 or AU43.
  const auto spec = test::make_spec({Emotion::Happiness}, 1, 2, 20, [](int, int, std::size_t c) { return c == 9 ? 0.5f : 0.0f; });
  const test::Blob blob(bank::write_bank(spec));
  auto opened = blob.open();
  ASSERT_TRUE(opened.ok()) << opened.error().what();
  const Bank bank = opened.value();
  auto made = LayeredExpresser::create(bank);
  ASSERT_TRUE(made.ok());
  LayeredExpresser face = made.value();
  BmlPlayer p(one(R"(<faceLexeme id="c" lexeme="CLOSE_EYES"/>
  <faceLexeme lexeme="OPEN_MOUTH"/>
  <faceFacs au="12" side="LEFT"/>
  <faceFacs au="15" side="RIGHT"/>
  <mien:emotion emotion="disgust"/>)"),
              face, bank);
  const auto& w = p.warnings();
  ASSERT_EQ(w.size(), 5u) << ::testing::PrintToString(w);
  EXPECT_EQ(w[0], "lexeme CLOSE_EYES: the bank has no control AU43; that part shows nothing");
  EXPECT_EQ(w[1], "lexeme OPEN_MOUTH: the bank has no control AU26; that part shows nothing");
  EXPECT_EQ(w[2], "lexeme OPEN_MOUTH: the bank has no control AU25; that part shows nothing");
  EXPECT_EQ(w[3], "<faceFacs> (line 4): the bank has no sided controls (AU12_L/AU12_R); LEFT and RIGHT are applied to both sides")
      << "once, not again for AU15";
  EXPECT_EQ(w[4], "<mien:emotion> (line 6): the bank has no variant of disgust; it shows nothing");
  p.advance(0.5f);
  face.update(0.5f);
  EXPECT_NEAR(face.weights()[static_cast<std::size_t>(bank.find_control("AU12"))], 0.5f, 1e-4f) << "LEFT drives the unsided AU12";
  EXPECT_NEAR(face.weights()[static_cast<std::size_t>(bank.find_control("AU15"))], 0.5f, 1e-4f);
}

TEST(BmlPlayer, SidedControlsAreUsedWhenTheBankHasThem) {
  bank::BankSpec spec;
  spec.name = "sided";
  spec.controls = {"AU1", "AU12_L", "AU12_R"};
  bank::VariantSpec v;
  v.id = "h";
  v.keyframes = {{0.0f, 0.5f, 0.5f}};
  spec.emotions[Emotion::Happiness] = {v};
  const test::Blob blob(bank::write_bank(spec));
  auto opened = blob.open();
  ASSERT_TRUE(opened.ok()) << opened.error().what();
  const Bank bank = opened.value();
  auto made = LayeredExpresser::create(bank);
  ASSERT_TRUE(made.ok());
  LayeredExpresser face = made.value();
  BmlPlayer p(one(R"(<faceLexeme lexeme="RAISE_LEFT_MOUTH_CORNER" amount="1" start="0" attackPeak="0.1"/>
  <faceLexeme lexeme="RAISE_MOUTH_CORNERS" amount="0.3" start="0" attackPeak="0.1"/>)"),
              face, bank);
  EXPECT_TRUE(p.warnings().empty()) << ::testing::PrintToString(p.warnings());
  p.advance(0.0f);
  face.update(0.1f);
  EXPECT_NEAR(face.weights()[1], 1.0f, 1e-4f) << "left: the lexeme";
  EXPECT_NEAR(face.weights()[2], 0.3f, 1e-4f) << "right: only the unsided lexeme, on both sided controls";
}

TEST(BmlPlayer, ShippedGreetingPlaysWithinUnitWeights) {
  Rig r;
  const auto blocks = parse_bml(shipped("greeting.bml"), "greeting.bml");
  BmlPlayer p(blocks.at(0), r.face, r.bank);
  ASSERT_EQ(p.warnings().size(), 1u) << "only the LEFT side on an unsided bank";
  float smile = 0, cheeks = 0;
  play(p, r.face, p.duration() + 1.0f, [&](float) {
    for (float w : r.face.weights()) {
      ASSERT_GE(w, 0.0f);
      ASSERT_LE(w, 1.0f);
    }
    smile = std::max(smile, r.w("AU12"));
    cheeks = std::max(cheeks, r.w("AU6"));
  });
  EXPECT_TRUE(p.done());
  EXPECT_GE(smile, 0.6f - 1e-3f);
  EXPECT_GE(cheeks, 0.5f - 1e-3f);
  for (const PlayerCall& c : p.calls()) EXPECT_TRUE(c.ok);
}

// ---- the partial realizer: gaze, head, speech, blink, shifts, feedback ------------------

// A bank of `controls` with one neutral happiness variant (for rigs that differ from the
// prototype bank only in which controls they have).
test::Blob neutral_bank(const std::string& name, std::vector<std::string> controls) {
  bank::BankSpec spec;
  spec.name = name;
  spec.controls = std::move(controls);
  bank::VariantSpec v;
  v.id = name;
  v.keyframes = {std::vector<float>(spec.controls.size(), 0.0f)};
  spec.emotions[Emotion::Happiness] = {v};
  return test::Blob(bank::write_bank(spec));
}

// The default controls (with the head AUs AU53/AU54 up/down, AU55/AU56 tilts) and AU45
// (blink), which the default head lacks.
struct HeadRig : Rig {
  HeadRig() : Rig(make()) {}
  static test::Blob make() {
    auto controls = bank::default_controls();
    controls.push_back("AU45");
    return neutral_bank("head", std::move(controls));
  }
};

// A bank made before the default head had AU53-AU56 (the default controls without them).
struct NodlessRig : Rig {
  NodlessRig() : Rig(make()) {}
  static test::Blob make() {
    std::vector<std::string> controls;
    for (const auto& c : bank::default_controls())
      if (c != "AU53" && c != "AU54" && c != "AU55" && c != "AU56") controls.push_back(c);
    return neutral_bank("nodless", std::move(controls));
  }
};

BmlOptions scene() {
  BmlOptions o;
  o.scene.targets = {{"camera", 0.0f, 0.0f}, {"door", 30.0f, -10.0f}};
  return o;
}

BmlBlock one_in(const std::string& body, const BmlOptions& o) { return parse_bml(block(body), "b.bml", o).at(0); }

TEST(BmlPartial, GazeLooksAtSceneTargetsAndOffsetsThenBack) {
  Rig r;
  const BmlBlock b = one_in(R"(<gaze id="g1" target="Door" start="0" relax="1" end="1.3"/>
  <gaze id="g2" target="camera" offsetAngle="20" offsetDirection="UPLEFT" start="2" end="3"/>
  <gazeShift target="camera" offsetAngle="10" offsetDirection="RIGHT" start="4"/>)", scene());
  ASSERT_EQ(b.behaviours.size(), 3u);
  EXPECT_FLOAT_EQ(b.behaviours[0].yaw, 30.0f) << "targets by name, case-insensitively";
  EXPECT_FLOAT_EQ(b.behaviours[0].pitch, -10.0f);
  EXPECT_NEAR(b.behaviours[1].yaw, 20.0f * 0.7071f, 1e-3f) << "UPLEFT: half up, half to the agent's left";
  EXPECT_NEAR(b.behaviours[1].pitch, 20.0f * 0.7071f, 1e-3f);
  EXPECT_FLOAT_EQ(b.behaviours[2].yaw, -10.0f) << "RIGHT is the agent's right: negative yaw";
  EXPECT_TRUE(b.behaviours[2].shift);
  BmlPlayer p(b, r.face, r.bank);
  play(p, r.face, 6.0f, [](float) {});
  std::vector<std::pair<PlayerCall::Kind, float>> looks;
  for (const PlayerCall& c : p.calls()) looks.push_back({c.kind, c.time});
  const std::vector<std::pair<PlayerCall::Kind, float>> want = {{PlayerCall::Kind::Look, 0.0f},
                                                                {PlayerCall::Kind::LookAhead, 1.0f},
                                                                {PlayerCall::Kind::Look, 2.0f},
                                                                {PlayerCall::Kind::LookAhead, 2.7f},
                                                                {PlayerCall::Kind::Look, 4.0f}};
  ASSERT_EQ(looks.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(looks[k].first, want[k].first) << k;
    EXPECT_NEAR(looks[k].second, want[k].second, 1e-4f) << k;
  }
  // The gaze reached the face: the eyes turned toward the target's side.
  Rig q;
  BmlPlayer left(one_in(R"(<gazeShift target="door"/>)", scene()), q.face, q.bank);
  play(left, q.face, 1.5f, [](float) {});
  EXPECT_GT(q.w("AU61"), 0.05f) << "eyes turned left (door at yaw 30)";
  EXPECT_LT(q.w("AU62"), 0.01f);
}

// Local maxima of a control's weight above `floor` while `p` plays to its end.
std::vector<float> peaks(Rig& r, BmlPlayer& p, const char* control, float floor = 0.05f) {
  std::vector<float> w;
  play(p, r.face, p.duration() + 0.5f, [&](float) { w.push_back(r.w(control)); });
  std::vector<float> out;
  for (std::size_t k = 1; k + 1 < w.size(); ++k)
    if (w[k] > floor && w[k] >= w[k - 1] && w[k] > w[k + 1]) out.push_back(w[k]);
  EXPECT_NEAR(w.back(), 0.0f, 1e-3f) << control << " back at rest";
  return out;
}

TEST(BmlPartial, HeadNodShakeAndTiltDriveTheHeadAusWithADampedTimeCourse) {
  {
    HeadRig r;
    BmlPlayer p(one(R"(<head lexeme="NOD" repetition="3" amount="0.6" start="0" end="2.4"/>)"), r.face, r.bank);
    const auto n = peaks(r, p, "AU54");
    ASSERT_EQ(n.size(), 3u) << "three nods: head down and up three times";
    EXPECT_NEAR(n[0], 0.6f, 0.02f);
    EXPECT_LT(n[1], n[0]);
    EXPECT_LT(n[2], n[1]) << "each nod smaller than the one before";
    EXPECT_TRUE(p.warnings().empty()) << ::testing::PrintToString(p.warnings());
  }
  {
    Rig r;
    BmlPlayer p(one(R"(<head type="shake" repeats="2" amount="0.5"/>)"), r.face, r.bank);  // SmartBody's spelling
    ASSERT_EQ(p.block().behaviours.at(0).head, HeadLexeme::Shake);
    EXPECT_NEAR(p.duration(), 0.3f + 0.4f * 2, 1e-4f) << "the default length: 0.4 s per shake";
    Rig r2;
    BmlPlayer p2(one(R"(<head type="shake" repeats="2" amount="0.5"/>)"), r2.face, r2.bank);
    EXPECT_EQ(peaks(r, p, "AU51").size(), 2u) << "left twice";
    EXPECT_EQ(peaks(r2, p2, "AU52").size(), 2u) << "right twice";
  }
  {
    HeadRig r;
    BmlPlayer p(one(R"(<head lexeme="TILT_LEFT" amount="0.4" start="0" attackPeak="0.2" relax="1" end="1.2"/>)"), r.face, r.bank);
    float mid = 0;
    play(p, r.face, 1.6f, [&](float t) {
      if (std::fabs(t - 0.6f) < 0.02f) mid = r.w("AU55");
    });
    EXPECT_NEAR(mid, 0.4f, 1e-3f) << "a tilt holds between ready and relax";
    EXPECT_NEAR(r.w("AU55"), 0.0f, 1e-3f);
  }
  {
    NodlessRig r;  // a bank without AU54: a nod is warned, never an error
    BmlPlayer p(one(R"(<head lexeme="NOD"/>)"), r.face, r.bank);
    ASSERT_EQ(p.warnings().size(), 1u);
    EXPECT_EQ(p.warnings()[0], "<head> (line 2) (head NOD): the bank has no control AU54; that part shows nothing");
  }
  EXPECT_EQ(warnings_of(block("<head lexeme=\"Aside_Left\"/>")).at(0),
            "b.bml:2: <head> skipped: head lexeme \"Aside_Left\" is not one mien performs (NOD, SHAKE, TILT, TILT_LEFT, TILT_RIGHT)");
}

TEST(BmlPartial, SpeechSaysItsTextAndItsSyncMarksAreSyncPoints) {
  const BmlBlock b = one(R"(<speech id="s1" start="0.5"><text>Hello there, <sync id="w"/>my friend.<sync id="z"/></text></speech>
  <faceLexeme id="f" lexeme="RAISE_BROWS" start="s1:w" end="s1:z+0.2"/>
  <mien:blink start="s1:end"/>)");
  ASSERT_EQ(b.behaviours.size(), 3u) << ::testing::PrintToString(b.warnings.size());
  const FaceBehaviour& s = b.behaviours[0];
  EXPECT_EQ(s.kind, BehaviourKind::Speech);
  EXPECT_EQ(s.text, "Hello there, my friend.");
  ASSERT_EQ(s.marks.size(), 2u);
  // The marks are when the speech layer reaches them: the same text timing it speaks by.
  Speech timing{std::vector<std::string>{}};
  timing.start(s.text);
  EXPECT_NEAR(s.marks[0].time, 0.5f + timing.time_of(std::string("Hello there, ").size()), 1e-4f);
  EXPECT_GT(s.marks[0].time, 1.0f);
  EXPECT_GT(s.marks[1].time, s.marks[0].time);
  EXPECT_NEAR(s.times.end, 0.5f + timing.duration(), 1e-4f);
  EXPECT_NEAR(b.behaviours[1].times.start, s.marks[0].time, 1e-5f);
  EXPECT_NEAR(b.behaviours[1].times.end, s.marks[1].time + 0.2f, 1e-5f);
  EXPECT_NEAR(b.behaviours[2].times.start, s.times.end, 1e-5f);
  Rig r;
  std::vector<std::pair<std::string, float>> said;
  BmlPlayer p(b, r.face, r.bank, [&](const FaceBehaviour& x, float late) { said.push_back({x.text, late}); });
  play(p, r.face, p.duration() + 0.1f, [](float) {});
  ASSERT_EQ(said.size(), 1u);
  EXPECT_EQ(said[0].first, "Hello there, my friend.");
  EXPECT_GE(said[0].second, 0.0f);
  EXPECT_LT(said[0].second, 1.0f / 30.0f) << "said the frame its start passed";
  // A reference to a mark the speech has not drops the behaviour, with one warning.
  const auto w = warnings_of(block(R"(<speech id="s"><text>Hi</text></speech><faceFacs au="1" start="s:nope"/>)"));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0], "b.bml:2: <faceFacs> dropped: start \"s:nope\" names sync point \"nope\", which <speech> has not (it has "
                  "start, end and its <sync> marks)");
}

TEST(BmlPartial, BlinksFollowTheRuntimesBlinkTimingOnAu45) {
  HeadRig r;
  const BmlBlock b = one(R"(<mien:blink id="b" start="1"/>)");
  const BlinkStatistics stats{};
  expect_times(b.behaviours.at(0), 1.0f, 1.0f + stats.close_seconds, 1.0f + stats.close_seconds + stats.closed_seconds,
               1.0f + stats.close_seconds + stats.closed_seconds + stats.open_seconds);
  BmlPlayer p(b, r.face, r.bank);
  float shut = 0;
  play(p, r.face, 2.0f, [&](float t) {
    if (t <= 1.0f) {
      EXPECT_NEAR(r.w("AU45"), 0.0f, 1e-4f);
    }
    shut = std::max(shut, r.w("AU45"));
  });
  EXPECT_GT(shut, 0.9f) << "the eyes close";
  EXPECT_NEAR(r.w("AU45"), 0.0f, 1e-3f) << "and open again";
  Rig d;  // the default head has no AU45: its AU43 (eyes closed) blinks
  BmlPlayer q(b, d.face, d.bank);
  float closed = 0;
  play(q, d.face, 2.0f, [&](float) { closed = std::max(closed, d.w("AU43")); });
  EXPECT_GT(closed, 0.9f);
  EXPECT_TRUE(q.warnings().empty()) << ::testing::PrintToString(q.warnings());
}

TEST(BmlPartial, ShiftsStayAfterTheirEnd) {
  Rig r;
  BmlPlayer p(one(R"(<faceShift lexeme="RAISE_MOUTH_CORNERS" amount="0.4" start="0" attackPeak="0.3" end="0.5"/>)"), r.face, r.bank);
  play(p, r.face, 3.0f, [](float) {});
  EXPECT_NEAR(r.w("AU12"), 0.4f, 1e-3f) << "faceShift changes the face until something else does";
}

TEST(BmlPartial, FeedbackReportsBlockAndSyncPointProgressInTimeOrderAndTheWarnings) {
  Rig r;
  const auto blocks = parse_bml(block(R"(<faceLexeme id="f" lexeme="RAISE_BROWS" start="0.2" attackPeak="0.5" relax="1" end="1.5"/>
  <gesture id="g" lexeme="BEAT"/>
  <faceFacs id="a" au="1" start="g:end"/>
  <speech id="s" start="f:relax"><text>Hi <sync id="m"/>you</text></speech>)"), "b.bml");
  BmlPlayer p(blocks.at(0), r.face, r.bank);
  std::vector<std::string> lines;
  for (const BmlFeedback& f : p.feedback()) lines.push_back(f.text());
  ASSERT_EQ(lines.size(), 2u) << "the parser's warnings come first" << ::testing::PrintToString(lines);
  EXPECT_EQ(lines[0], "warning b.bml:3: <gesture> skipped: mien performs faces, gaze, head nods/shakes/tilts, speech and "
                      "blinks, not <gesture>");
  EXPECT_EQ(lines[1], "warning b.bml:4: <faceFacs> dropped: start \"g:end\" refers to \"g\", which was skipped");
  play(p, r.face, 0.6f, [](float) {});
  const std::size_t after_peak = p.feedback().size();
  play(p, r.face, p.duration() + 0.2f, [](float) {});
  EXPECT_EQ(after_peak, 2u + 3u) << "block start, f:start, f:attackPeak by 0.6 s";
  std::vector<std::string> progress;
  float last = -1;
  for (const BmlFeedback& f : p.feedback()) {
    if (f.kind == BmlFeedback::Kind::Warning) continue;
    EXPECT_GE(f.time, last) << f.text();
    last = f.time;
    progress.push_back(f.kind == BmlFeedback::Kind::SyncPoint ? f.behaviour + ":" + f.sync
                       : f.kind == BmlFeedback::Kind::BlockStart ? std::string("block start")
                                                                 : std::string("block end"));
  }
  const std::vector<std::string> want = {"block start", "f:start", "f:attackPeak", "f:relax", "s:start",
                                         "s:m", "f:end", "s:end", "block end"};
  EXPECT_EQ(progress, want);
  EXPECT_TRUE(p.done());
}

TEST(BmlPartial, ActWrappersAndBlocksWithoutIdAreAccepted) {
  const auto blocks = parse_bml(R"(<?xml version="1.0"?>
<act>
  <participant id="doctor" role="actor"/>
  <bml><face type="facs" au="2" ready="0.3" relax="1"/></bml>
  <bml><head type="NOD"/></bml>
</act>)", "sb.xml");
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].id, "bml1");
  EXPECT_EQ(blocks[1].id, "bml2");
  ASSERT_EQ(blocks[0].behaviours.size(), 1u);
  EXPECT_EQ(blocks[0].behaviours[0].kind, BehaviourKind::Facs);
  expect_times(blocks[0].behaviours[0], 0.0f, 0.3f, 1.0f, 1.4f);  // SmartBody's ready is BML 1.0's attackPeak
  ASSERT_EQ(blocks[0].warnings.size(), 2u);
  EXPECT_EQ(blocks[0].warnings[0].text(), "sb.xml:3: <participant> skipped: not a <bml> block (mien performs BML only)");
  EXPECT_EQ(blocks[0].warnings[1].text(), "sb.xml:4: <bml> has no id (BML 1.0 requires one); called \"bml1\"");
}

TEST(BmlPartial, HostileInputIsBoundedAndQuoted) {
  // The reproducers of issue 27 item 7 (../shared/repro/hostile-2): a one-hour faceFacs
  // and 80 000 attributes on one element are refused in one line naming the limit.
  EXPECT_EQ(error_of(R"(<bml id="b" xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:mien="urn:mien:bml:1"><faceFacs au="12" start="0" end="3600"/></bml>)"),
            "b.bml:1: end \"3600\" is more than 600 s (the limit for a sync point)");
  std::string attrs = R"(<bml id="b" xmlns="http://www.bml-initiative.org/bml/bml-1.0"><faceLexeme id="a" lexeme="RAISE_BROWS" )";
  for (int i = 0; i < 80000; ++i) attrs += "a" + std::to_string(i) + "=\"1\" ";
  attrs += "/></bml>";
  EXPECT_EQ(error_of(attrs), "b.bml:1: an element has more than 64 attributes (the limit per element)");
  // Entities cannot be declared (no DOCTYPE), so none can be expanded.
  EXPECT_EQ(error_of("<!DOCTYPE lolz [<!ENTITY lol \"lol\"><!ENTITY lol2 \"&lol;&lol;\">]>\n<bml id=\"b\">&lol2;</bml>"),
            "b.bml:1: a DOCTYPE declaration: BML is read without DTDs or entities; remove the <!DOCTYPE ...> part");
  // Control characters from the file never reach a message raw.
  const auto w = warnings_of(block("\x1b[2Jhello<faceFacs au=\"1\" \nspeed=\"\x1b]0;x\x07\"/>"));
  ASSERT_FALSE(w.empty());
  for (const std::string& x : w) EXPECT_EQ(x.find('\x1b'), std::string::npos) << x;
  // Broken UTF-8 in an element's name and a control byte in a mark's id are escaped too.
  const auto bad = warnings_of(block("<\xff\xfe/><speech id=\"s\"><text>a<sync id=\"&#27;\"/>b</text></speech>"));
  ASSERT_EQ(bad.size(), 1u) << ::testing::PrintToString(bad);
  EXPECT_EQ(bad[0], "b.bml:2: <\"\\xff\\xfe\"> skipped: not a behaviour mien knows");
  // Attributes in quotes that hold '=' and '>' are not miscounted.
  EXPECT_EQ(parse_bml(block(R"(<speech id="s"><text>a = b > c</text></speech>)"), "b.bml").at(0).behaviours.size(), 1u);
}

// ---- real BML written for other realizers (tests/eca_demo/data/bml_real/README.md) ----------

std::string real(const std::string& name) {
  std::ifstream in(std::string(MIEN_SOURCE_DIR) + "/tests/eca_demo/data/bml_real/" + name, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string kind_name(BehaviourKind k) {
  switch (k) {
    case BehaviourKind::Lexeme: return "lexeme";
    case BehaviourKind::Facs: return "facs";
    case BehaviourKind::Emotion: return "emotion";
    case BehaviourKind::Gaze: return "gaze";
    case BehaviourKind::Head: return "head";
    case BehaviourKind::Speech: return "speech";
    case BehaviourKind::Blink: return "blink";
  }
  return "?";
}

TEST(BmlReal, FilesFromOtherRealizersPlayWhatMienCanAndSkipTheRest) {
  struct Case {
    const char* file;
    const char* played;   // the kinds performed, in document order
    const char* skipped;  // the elements skipped or dropped, in document order
  };
  const Case cases[] = {
      {"smartbody_test-yes.xml", "head", ""},
      {"smartbody_test-no.xml", "head", ""},
      {"smartbody_test-speech-ssml.xml", "speech", ""},
      {"smartbody_test-gaze-keys.xml", "", "gaze"},
      {"smartbody_test-blend-curve-ready-relax-head-nod.xml", "speech", "head"},
      {"smartbody_gaze-jut-forward.xml", "gaze", ""},
      {"smartbody_demo-joke_line4.xml", "speech head", "sbm:animation gaze"},
      {"smartbody_test-events.xml", "speech head facs facs facs", "participant turn animation event event"},
      {"greta_backchannel_nod_once_big.xml", "head", "fml"},
      {"greta_backchannel_tilt_left.xml", "", "head fml"},
      {"greta_GazeShift_MM_BML.xml", "speech", "greta:torso"},
      {"greta_1-Welcome.xml", "speech", "fml"},
      {"greta_continuer_yes.xml", "speech", "fml"},
      {"asap_offline_speech_test.xml", "speech", ""},
  };
  BmlOptions o;
  o.scene.targets = {{"camera", 0.0f, 0.0f}, {"user", 0.0f, 0.0f}, {"listener", 0.0f, 0.0f}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string text = real(c.file);
    ASSERT_FALSE(text.empty());
    const auto blocks = parse_bml(text, c.file, o);
    std::string played, skipped;
    for (const BmlBlock& b : blocks) {
      for (const FaceBehaviour& x : b.behaviours) played += (played.empty() ? "" : " ") + kind_name(x.kind);
      for (const BmlWarning& w : b.warnings) {
        EXPECT_EQ(w.text().find_first_of("\r\n"), std::string::npos) << w.text();
        EXPECT_EQ(w.text().rfind(std::string(c.file) + ":", 0), 0u) << w.text();
        if (w.message.rfind("skipped", 0) == 0 || w.message.rfind("dropped", 0) == 0)
          skipped += (skipped.empty() ? "" : " ") + w.element;
      }
      Rig r;
      BmlPlayer p(b, r.face, r.bank);
      play(p, r.face, p.duration() + 0.5f, [&](float) {
        for (float w : r.face.weights()) ASSERT_TRUE(w >= 0.0f && w <= 1.0f);
      });
      EXPECT_TRUE(p.done());
      ASSERT_FALSE(p.feedback().empty());
      EXPECT_EQ(std::count_if(p.feedback().begin(), p.feedback().end(),
                              [](const BmlFeedback& f) { return f.kind == BmlFeedback::Kind::BlockEnd; }),
                1);
    }
    EXPECT_EQ(played, c.played);
    EXPECT_EQ(skipped, c.skipped);
  }
}

}  // namespace
}  // namespace mien::eca
