// The search page's section results (book/_ext/section_search.py adds this script to
// search.html alone and writes the index it loads, _static/section-index.js).
//
// Sphinx's own results link to whole pages, and their summaries need the pages fetched,
// which a browser refuses for a book opened from the file system. This script reads the
// query from "?q=", finds the sections whose title or text contains every word of it, and
// lists them above Sphinx's results: the numbered section title linked to its anchor, the
// chapter, and the text around the first hit with the words marked.
//
// A word matches at the start of a word ("coil" finds "coiling", not "recoil"), in any
// case; a word in Chinese (or another script written without spaces) matches anywhere.
// A word written "-word" excludes the sections that contain it (as in Sphinx's search).
// Sections with words in their title come first, then those with the most hits.
(function () {
  "use strict";
  var script = document.currentScript;
  var SHOWN = 20; // results shown at first; a button shows the rest
  var BEFORE = 70, LENGTH = 240; // the snippet: characters before the first hit, in all
  var UNSPACED = /^[\p{Script=Han}\p{Script=Hiragana}\p{Script=Katakana}\p{Script=Hangul}]/u;

  function escapeRegExp(text) {
    return text.replace(/[.*+?^${}()|[\]\\]/g, "\\$&");
  }

  // The words of a query: lower case, without quotes and punctuation around them.
  function parseQuery(query) {
    var wanted = [], excluded = [];
    query.split(/\s+/).forEach(function (raw) {
      var exclude = raw.length > 1 && raw[0] === "-";
      var word = (exclude ? raw.slice(1) : raw)
        .replace(/^[^\p{L}\p{N}]+|[^\p{L}\p{N}]+$/gu, "").toLowerCase();
      if (!word) return;
      var list = exclude ? excluded : wanted;
      if (list.indexOf(word) < 0) list.push(word);
    });
    return { wanted: wanted, excluded: excluded };
  }

  // A word's pattern: group 1 is what precedes it (a word boundary), group 2 the word.
  function pattern(word) {
    var body = escapeRegExp(word).replace(/'/g, "['\u2019]"); // the book writes ’
    var start = UNSPACED.test(word) ? "()" : "(^|[^\\p{L}\\p{N}])";
    return new RegExp(start + "(" + body + ")", "giu");
  }

  // [start, end) of every match of the patterns in text, sorted, overlaps merged.
  function ranges(text, patterns) {
    var found = [];
    patterns.forEach(function (re) {
      re.lastIndex = 0;
      var m;
      while ((m = re.exec(text)) !== null) {
        var start = m.index + m[1].length;
        found.push([start, start + m[2].length]);
        if (m[0].length === 0) re.lastIndex++;
      }
    });
    found.sort(function (a, b) { return a[0] - b[0]; });
    var merged = [];
    found.forEach(function (r) {
      var last = merged[merged.length - 1];
      if (last && r[0] <= last[1]) last[1] = Math.max(last[1], r[1]);
      else merged.push(r.slice());
    });
    return merged;
  }

  function count(text, re) {
    re.lastIndex = 0;
    var n = 0;
    while (re.exec(text) !== null) n++;
    return n;
  }

  // text[start, end) into element, with the ranges inside it marked.
  function fill(element, text, marks, start, end) {
    var at = start;
    marks.forEach(function (r) {
      var a = Math.max(r[0], start), b = Math.min(r[1], end);
      if (b <= a || a < at) return;
      element.appendChild(document.createTextNode(text.slice(at, a)));
      var mark = document.createElement("mark");
      mark.textContent = text.slice(a, b);
      element.appendChild(mark);
      at = b;
    });
    element.appendChild(document.createTextNode(text.slice(at, end)));
  }

  // The snippet's bounds: from a little before the first hit, cut at spaces.
  function window_(text, first) {
    var start = Math.max(0, first - BEFORE);
    if (start > 0) {
      var space = text.indexOf(" ", start);
      start = space >= 0 && space < first ? space + 1 : start;
    }
    var end = Math.min(text.length, start + LENGTH);
    if (end < text.length) {
      var back = text.lastIndexOf(" ", end);
      end = back > first ? back : end;
    }
    return [start, end];
  }

  function search(index, query) {
    var parsed = parseQuery(query);
    if (!parsed.wanted.length) return null;
    var wanted = parsed.wanted.map(pattern), excluded = parsed.excluded.map(pattern);
    var hits = [];
    index.sections.forEach(function (section, order) {
      var title = section[2], text = section[3];
      var titleHits = 0, textHits = 0;
      for (var i = 0; i < wanted.length; i++) {
        var inTitle = count(title, wanted[i]), inText = count(text, wanted[i]);
        if (!inTitle && !inText) return;
        titleHits += inTitle ? 1 : 0;
        textHits += inText;
      }
      for (var j = 0; j < excluded.length; j++) {
        if (count(title, excluded[j]) || count(text, excluded[j])) return;
      }
      hits.push({ section: section, order: order, titleHits: titleHits, textHits: textHits });
    });
    hits.sort(function (a, b) {
      return b.titleHits - a.titleHits || b.textHits - a.textHits || a.order - b.order;
    });
    return { words: parsed.wanted, patterns: wanted, hits: hits };
  }

  function item(index, hit, patterns, root) {
    var section = hit.section, page = index.pages[section[0]];
    var title = section[2], text = section[3];
    var li = document.createElement("li");
    var link = document.createElement("a");
    link.className = "dragon-section-title";
    link.href = new URL(page[0] + (section[1] ? "#" + section[1] : ""), root).href;
    fill(link, title, ranges(title, patterns), 0, title.length);
    li.appendChild(link);
    if (page[1] !== title) {
      var chapter = document.createElement("span");
      chapter.className = "dragon-section-chapter";
      chapter.textContent = page[1];
      li.appendChild(chapter);
    }
    if (text) {
      var marks = ranges(text, patterns);
      var bounds = window_(text, marks.length ? marks[0][0] : 0);
      var snippet = document.createElement("p");
      snippet.className = "dragon-section-snippet";
      if (bounds[0] > 0) snippet.appendChild(document.createTextNode("… "));
      fill(snippet, text, marks, bounds[0], bounds[1]);
      if (bounds[1] < text.length) snippet.appendChild(document.createTextNode(" …"));
      li.appendChild(snippet);
    }
    return li;
  }

  function show(index, query) {
    var found = search(index, query);
    var results = document.getElementById("search-results");
    if (!found || !results) return;
    var root = new URL("..", script.src); // the book's top: _static/..
    var box = document.createElement("section");
    box.id = "dragon-section-results";
    box.className = "dragon-section-results";
    var heading = document.createElement("h2");
    heading.textContent = "Sections";
    box.appendChild(heading);
    var summary = document.createElement("p");
    summary.className = "dragon-section-summary";
    var n = found.hits.length;
    summary.textContent = n
      ? n + (n === 1 ? " section contains " : " sections contain ") +
        (found.words.length === 1 ? "the word." : "every word.")
      : "No section contains " + (found.words.length === 1 ? "the word." : "every word.");
    box.appendChild(summary);
    var list = document.createElement("ol");
    list.className = "dragon-section-list";
    found.hits.slice(0, SHOWN).forEach(function (hit) {
      list.appendChild(item(index, hit, found.patterns, root));
    });
    box.appendChild(list);
    if (n > SHOWN) {
      var more = document.createElement("button");
      more.type = "button";
      more.className = "dragon-section-more";
      more.textContent = "Show all " + n + " sections";
      more.addEventListener("click", function () {
        found.hits.slice(SHOWN).forEach(function (hit) {
          list.appendChild(item(index, hit, found.patterns, root));
        });
        more.remove();
      });
      box.appendChild(more);
    }
    results.parentNode.insertBefore(box, results);
  }

  function start() {
    var query = new URLSearchParams(window.location.search).get("q");
    if (!query || !query.trim() || !document.getElementById("search-results")) return;
    if (window.dragonSectionIndex) return show(window.dragonSectionIndex, query);
    var loader = document.createElement("script"); // loaded here: only when searching
    loader.src = new URL("section-index.js", script.src).href;
    loader.onload = function () { show(window.dragonSectionIndex, query); };
    loader.onerror = function () { console.warn("section-search: no " + loader.src); };
    document.head.appendChild(loader);
  }

  // exposed for the tests and for a look from the console
  window.dragonSectionSearch = { parseQuery: parseQuery, search: search };
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
