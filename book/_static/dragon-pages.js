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
      var note = document.createElement("p");
      note.textContent = "Frames " + picks.map(function (i) { return i + 1; }).join(", ") +
        " of the " + n + " of the animation (played on the book's web page).";
      strip.appendChild(note);
      box.parentNode.insertBefore(strip, box.nextSibling);
    });
  }

  function ready() { linkFigures(); printStrips(); }
  if (document.readyState === "loading") {
    document.addEventListener("DOMContentLoaded", ready);
  } else {
    ready();
  }
  window.addEventListener("load", printStrips);  // the players start when the page has loaded
})();
