"""Find markers in an image file (or one webcam frame) and draw them.

    python detect_image.py PHOTO.jpg [--grid 6x6] [--out annotated.png]
    python detect_image.py --webcam 0            # needs OpenCV (opencv-python)

Without OpenCV the image is read by hopdrone (as `hopdrone detect` reads it) and the result is
printed; with OpenCV the markers are also drawn and written to --out.
"""

import argparse
import sys

import hopdrone

try:
    import cv2
except ImportError:  # hopdrone itself never needs OpenCV
    cv2 = None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("image", nargs="?", help="PNG or JPEG file")
    ap.add_argument("--webcam", type=int, help="read one frame from this camera instead (OpenCV)")
    ap.add_argument("--grid", default="10x10", help="data cells of the markers, RxC")
    ap.add_argument("--patterns", help="a pattern file to name the markers by ('builtin' for the built-in set)")
    ap.add_argument("--out", default="annotated.png", help="where to write the drawing (OpenCV)")
    args = ap.parse_args()

    if args.webcam is not None:
        if cv2 is None:
            sys.exit("--webcam needs OpenCV: pip install opencv-python")
        cap = cv2.VideoCapture(args.webcam)
        ok, frame = cap.read()
        cap.release()
        if not ok:
            sys.exit(f"camera {args.webcam} gave no frame")
    elif args.image:
        # BGR, as OpenCV would give it; the detector converts with OpenCV's grey weights.
        frame = hopdrone.read_image(args.image, color=True)
    else:
        ap.error("give an image file or --webcam N")

    recognizer = None
    if args.patterns:
        pats = hopdrone.Patterns.builtin() if args.patterns == "builtin" else hopdrone.Patterns.load(args.patterns)
        recognizer = hopdrone.Recognizer(pats, rule="dense")
        args.grid = "x".join(map(str, pats.grid))

    detector = hopdrone.Detector(grid=args.grid)
    detections, times = detector.detect_timed(frame)
    print(f"{len(detections)} marker(s) in {times['total']:.2f} ms")
    for i, d in enumerate(detections):
        label = f"#{i}"
        if recognizer is not None:
            seen = recognizer.recognize(d)
            label += f" {seen[0]} ({seen[1]} deg)" if seen else " (no pattern)"
        print(f"  {label}: corners {d.corners.astype(float).round(1).tolist()} margin {d.margin:.2f}")
        if cv2 is not None:
            pts = d.corners.reshape(-1, 1, 2).astype("int32")
            cv2.polylines(frame, [pts], True, (0, 255, 0), 2)
            cv2.circle(frame, tuple(int(v) for v in d.corners[0]), 5, (0, 0, 255), -1)
            cv2.putText(frame, label, tuple(int(v) for v in d.corners[0]), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (0, 0, 255), 2)
    if cv2 is not None:
        cv2.imwrite(args.out, frame)
        print(f"drawn into {args.out}")


if __name__ == "__main__":
    main()
