// The book's pages on a phone and on paper (see dragon.css, "@media print").
(function () {
  // 1. A figure opens at full size when tapped: on a phone a figure drawn for the 672 px
  //    column is shown at about half its size, and the reader can zoom the image itself.
  function linkFigures() {
    document.querySelectorAll(".cell_output img, figure img").forEach(function (img) {
      if (img.closest("a") || !img.src || img.src.startsWith("data:")) return;
      if (img.closest(".dragon-explorer, .animation")) return;
      var link = document.createElement("a");
      link.href = img.src;
      link.className = "dragon-full-size";
      link.title = "Open the figure at full size";
      img.parentNode.insertBefore(link, img);
      link.appendChild(img);
    });
  }

  // 2. On paper an animation is a strip of a few of its frames (matplotlib's player keeps
  //    them as "anim<id>.frames"); on screen the strip is hidden.
  var STRIP = 4;
  function printStrips() {
    document.querySelectorAll("img[id^='_anim_img']").forEach(function (img) {
      var player = window["anim" + img.id.slice("_anim_img".length)];
      var box = img.closest(".animation");
      if (!player || !player.frames || !box || box.nextElementSibling &&
          box.nextElementSibling.classList.contains("dragon-print-strip")) return;
      var n = player.frames.length;
      var strip = document.createElement("div");
      strip.className = "dragon-print-strip";
      var picks = [];
      for (var k = 0; k < Math.min(STRIP, n); k++) {
        var i = Math.round(k * (n - 1) / Math.max(1, Math.min(STRIP, n) - 1));
        if (picks.indexOf(i) < 0) picks.push(i);
      }
      picks.forEach(function (i) {
        var frame = document.createElement("img");
        frame.src = player.frames[i].src;
        frame.alt = "frame " + (i + 1) + " of " + n;
        strip.appendChild(frame);
      });
      var numbers = picks.map(function (i) { return i + 1; });
      var last = numbers.pop();
      var note = document.createElement("p");
      note.textContent = "Frames " + (numbers.length ? numbers.join(", ") + " and " : "") +
        last + " of " + n + " (the animation plays on the book's web page).";
      var first = player.frames[picks[0]];
      var wide = function () {
        if (first.naturalWidth > 1.3 * first.naturalHeight) strip.classList.add("dragon-wide-frames");
      };
      if (first.complete) wide(); else first.addEventListener("load", wide);
      strip.appendChild(note);
      box.parentNode.insertBefore(strip, box.nextSibling);
    });
  }

  // 3. A widget's state or an animation's frame, tapped on a narrow screen, toggles
  //    between the column's width and its own size (scrolled sideways in its box).
  function zoomOnTap(event) {
    var img = event.target;
    if (!(img instanceof HTMLImageElement) || window.innerWidth > 600) return;
    if (!img.matches(".dragon-explorer img.dragon-state, .animation img")) return;
    var box = img.parentNode;
    if (!box.classList.contains("dragon-zoom-box")) {
      box = document.createElement("div");
      box.className = "dragon-zoom-box";
      img.parentNode.insertBefore(box, img);
      box.appendChild(img);
    }
    img.classList.toggle("dragon-zoomed");
  }
  document.addEventListener("click", zoomOnTap);

  // 4. A displayed equation wider than the column is set smaller until it fits (MathJax 3
  //    does not break lines), down to 75 % (70 % on a wide screen); what still does not
  //    fit, on a phone, scrolls sideways in its own box (dragon.css).
  //    All are reset, then all measured, then all set: one layout for the page, not one
  //    an equation (a page of formulas has a hundred). "Reset" is to MathJax's own size,
  //    kept at the first fitting: MathJax scales every formula to the text's x-height
  //    (127 % with this theme's font), so a displayed equation matches the inline ones;
  //    clearing it would set every displayed equation a fifth smaller than the text's.
  function fitEquations() {
    var least = window.innerWidth <= 600 ? 75 : 70;
    var shown = Array.prototype.slice.call(
      document.querySelectorAll('mjx-container[display="true"]'));
    shown.forEach(function (m) {
      if (!("mathjaxSize" in m.dataset)) { m.dataset.mathjaxSize = m.style.fontSize; }
      m.style.fontSize = m.dataset.mathjaxSize;
    });
    shown.map(function (m) { return [m.clientWidth, m.scrollWidth]; })
      .forEach(function (size, k) {
        var room = size[0], need = size[1];
        if (need > room + 1) {
          var own = parseFloat(shown[k].dataset.mathjaxSize) || 100;
          var part = Math.max(least, Math.floor(100 * room / need));
          shown[k].style.fontSize = (own * part / 100).toFixed(1) + "%";
        }
      });
  }
  function whenTypeset(tries) {
    var mj = window.MathJax;
    if (mj && mj.startup && mj.startup.promise) {
      mj.startup.promise.then(function () {
        fitEquations();
        document.documentElement.dataset.equationsFitted = "";  // for the tests to wait on
      });
    } else if ((tries || 0) < 50 && document.querySelector('script[src*="mathjax"]')) {
      setTimeout(function () { whenTypeset((tries || 0) + 1); }, 200);
    } else {
      document.documentElement.dataset.equationsFitted = "";  // no MathJax (to come)
    }
  }
  window.addEventListener("load", function () { whenTypeset(0); });
  window.addEventListener("resize", fitEquations);

  function ready() { linkFigures(); printStrips(); }
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", ready);
  } else {
    ready();
  }
  window.addEventListener("load", printStrips);  // the players start when the page has loaded
})();
